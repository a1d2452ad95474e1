#pragma once
/// \file Calibration: every number fitted to the real robot, as data (calibration/*.yaml).
#include <string>

#include "foresight/ir_lookup.hpp"
#include "foresight/ir_ray_model.hpp"

namespace foresight {

/// The motors: stepper motors driven at a commanded number of steps per second.
struct MotorCalibration {
  double steps_per_revolution = 1000.0;  ///< motor steps per wheel turn
  double max_speed_steps_s = 1000.0;     ///< commands are clamped to +-this
  /// Half-width of the uniform noise added to each wheel's speed at each control step
  /// (steps/s): the minimal model's motion noise.
  double wheel_speed_noise_steps_s = 0.0;
};

/// Everything fitted. Loaded once into the immutable scene.
struct Calibration {
  std::string source;       ///< file it was loaded from
  std::string produced_by;  ///< the command line that produced it
  MotorCalibration motor;
  IrLookupModel ir_lookup;
  bool has_ir_ray = false;  ///< whether the file holds an `ir_ray` section
  IrRayModel ir_ray;        ///< the ray model (raycast, dynamic); defaults when !has_ir_ray
};

/// Reads a calibration YAML file. Throws InputError `file:line: what` for a missing file,
/// malformed YAML, an unknown key, a wrong type or an out-of-range value.
Calibration load_calibration(const std::string& path);

/// The calibration as YAML text that load_calibration reads back to an equal value.
std::string format_calibration_yaml(const Calibration& calibration);

}  // namespace foresight
