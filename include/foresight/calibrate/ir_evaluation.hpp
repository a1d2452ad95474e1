#pragma once
/// \file How well an IR model explains a sweep: RMS of the readings about the model's expected
/// reading, overall, per sensor, per sheet angle and per surface, next to the sweep's own noise
/// floor (the RMS spread of repeated readings within a cell, which no model can beat).
#include <array>
#include <map>
#include <string>
#include <vector>

#include "foresight/calibrate/ir_sweep.hpp"
#include "foresight/export.hpp"
#include "foresight/sensor/ir_lookup.hpp"
#include "foresight/sensor/ir_ray_model.hpp"

namespace foresight {

/// RMS figures of one model on one sweep (counts).
struct IrEvaluation {
  std::string model;  ///< "ray" or "lookup"
  double rms_counts = 0.0;
  std::array<double, kIrSensorCount> per_sensor_rms_counts{};
  std::map<long, double> per_angle_rms_counts;  ///< key: sheet angle in whole degrees
  std::map<std::string, double> per_surface_rms_counts;
  std::map<std::string, double> per_surface_noise_floor_counts;  ///< each surface's own floor
  double noise_floor_counts = 0.0;
  std::array<double, kIrSensorCount> per_sensor_noise_floor_counts{};
  long readings = 0;
};

/// The ray model (with `rays` rays per sensor) on `sweep`: each reading against
/// expected_sweep_reading of its cell. Throws InputError `sweep_file:line: ...` at the first
/// reading on a surface the model has no reflectance for.
FORESIGHT_API IrEvaluation evaluate_ray_model(const IrRayModel& model, int rays,
                                              const std::vector<SweepReading>& sweep,
                                              const std::string& sweep_file);

/// The minimal model's lookup tables on `sweep`: its single ray along the nominal axis meets the
/// sheet at the sweep distance whatever the angle, and the tables ignore the surface, so each
/// reading is compared with clamp(table_i(d), 0, 4095).
FORESIGHT_API IrEvaluation evaluate_lookup_model(const IrLookupModel& model,
                                                 const std::vector<SweepReading>& sweep);

}  // namespace foresight
