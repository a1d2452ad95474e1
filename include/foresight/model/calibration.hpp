#pragma once
/// \file Calibration: every number fitted to the real robot, as data (calibration/*.yaml).
#include <map>
#include <string>

#include "foresight/export.hpp"
#include "foresight/sensor/ir_lookup.hpp"
#include "foresight/sensor/ir_ray_model.hpp"

namespace foresight {

/// The motors: stepper motors driven at a commanded number of steps per second.
struct MotorCalibration {
  double steps_per_revolution = 1000.0;  ///< motor steps per wheel turn
  double max_speed_steps_s = 1000.0;     ///< commands are clamped to +-this
  /// Half-width of the uniform noise added to each wheel's speed at each control step
  /// (steps/s): the minimal model's motion noise.
  double wheel_speed_noise_steps_s = 0.0;
  /// First-order lag of each wheel's speed behind its command (s); 0: instantaneous.
  double lag_time_constant_s = 0.0;
};

/// Effective wheel geometry fitted to tracked motion; when present it replaces the URDF's
/// nominal radii and separation in every simulator.
struct WheelGeometryCalibration {
  bool present = false;
  double left_wheel_radius_m = 0.0;
  double right_wheel_radius_m = 0.0;
  double wheel_separation_m = 0.0;
};

/// Where the motion-capture system's tracked pivot sits in the robot frame B (metres): the
/// tracked position is X_WB * (pivot_x_m, pivot_y_m).
struct TrackingCalibration {
  double pivot_x_m = 0.0;
  double pivot_y_m = 0.0;
};

/// What a fidelity leaves out of the robot, drawn once per rollout so that the rollouts spread
/// as runs of the real robot do (calibrate spread fits it per fidelity):
///   each wheel's speed is multiplied by 1 + g_w,   g_w ~ N(0, wheel_gain_sd^2);
///   each IR sensor's reflected part is multiplied by 1 + e_i,   e_i ~ N(0, ir_gain_sd^2),
///   i.e. reading = far + (1 + e_i) (reading - far), far the reading with nothing in range.
/// Both are independent across wheels, sensors and rollouts.
struct ProcessNoise {
  double wheel_gain_sd = 0.0;
  double ir_gain_sd = 0.0;
  /// 0: each wheel's gain holds for the whole rollout; > 0: it wanders about 1 as an
  /// Ornstein-Uhlenbeck process of this correlation time (s) with standard deviation
  /// wheel_gain_sd (rollout_draw.hpp WheelGainDrift).
  double wheel_gain_time_s = 0.0;
  /// 0: the gains' deviations are normal; k > 0 (any real number up to 30): each rollout scales
  /// all its deviations by sqrt(k / chi2_k) (one chi-square draw with k degrees of freedom), so
  /// that they follow Student's t with k degrees of freedom: most rollouts close to the nominal
  /// robot, a few far (rollout_draw.hpp says how chi2_k is drawn).
  double tail_dof = 0.0;
};

/// How far predictions spread, and how uncertain what they start from is.
struct FORESIGHT_API SpreadCalibration {
  bool present = false;  ///< whether the file holds a `spread` section
  /// The tracking's own noise: white jitter of each tracked position coordinate and heading.
  double tracking_position_sd_m = 0.0;
  double tracking_heading_sd_rad = 0.0;
  /// How far a hand-placed start is from its nominal pose (e.g. the repeats' start), per
  /// position coordinate and in heading.
  double placed_start_position_sd_m = 0.0;
  double placed_start_heading_sd_rad = 0.0;
  /// Per fidelity preset (minimal, raycast, dynamic): its process noise.
  std::map<std::string, ProcessNoise> process;

  /// The process noise of `preset`; zero when the calibration has none for it.
  ProcessNoise process_for(const std::string& preset) const;
};

/// Everything fitted. Loaded once into the immutable scene.
struct Calibration {
  std::string source;       ///< file it was loaded from
  std::string produced_by;  ///< the command line that produced it
  MotorCalibration motor;
  WheelGeometryCalibration wheels;
  TrackingCalibration tracking;
  IrLookupModel ir_lookup;
  bool has_ir_ray = false;  ///< whether the file holds an `ir_ray` section
  IrRayModel ir_ray;        ///< the ray model (raycast, dynamic); defaults when !has_ir_ray
  SpreadCalibration spread;
};

/// Reads a calibration YAML file. Throws InputError `file:line: what` for a missing file,
/// malformed YAML, an unknown key, a wrong type or an out-of-range value.
FORESIGHT_API Calibration load_calibration(const std::string& path);

/// The calibration as YAML text that load_calibration reads back to an equal value.
FORESIGHT_API std::string format_calibration_yaml(const Calibration& calibration);

}  // namespace foresight
