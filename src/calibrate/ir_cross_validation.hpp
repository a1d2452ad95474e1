#pragma once
/// \file Cross-validation of the ray IR model: fitted on one half of a sweep, scored on the other,
/// both ways round, for each way of splitting the sweep (ir_sweep.hpp SweepSplit). A fit that
/// only memorised its sweep scores well in sample and badly here.
#include <array>
#include <string>
#include <vector>

#include "foresight/calibrate/ir_ray_fit.hpp"
#include "foresight/calibrate/ir_sweep.hpp"

namespace foresight {

/// One fold: fitted on half `fit_half`, scored on the other half.
struct IrFold {
  SweepSplit split = SweepSplit::repeats;
  int fit_half = 0;
  double rms_counts = 0.0;          ///< readings of the other half about the fitted model
  double noise_floor_counts = 0.0;  ///< the other half's own within-cell spread
  std::array<double, kIrSensorCount> per_sensor_rms_counts{};
  std::array<double, kIrSensorCount> per_sensor_noise_floor_counts{};
  IrRayModel model;  ///< what the half fitted
  double ratio_to_noise_floor() const { return rms_counts / noise_floor_counts; }
};

/// The four folds: split by repeats (halves 0, 1), then by cells (halves 0, 1). Throws
/// InputError as fit_ray_model does for a half it cannot fit (naming `origin`).
std::vector<IrFold> cross_validate_ray_model(const std::vector<SweepReading>& sweep,
                                             const IrRayFitOptions& options,
                                             const std::string& origin);

/// "repeats" or "cells".
std::string to_string(SweepSplit split);

}  // namespace foresight
