// Cross-validation of the ray IR model (see calibrate/ir_cross_validation.hpp).
#include "calibrate/ir_cross_validation.hpp"

#include "foresight/calibrate/ir_evaluation.hpp"

namespace foresight {

std::vector<IrFold> cross_validate_ray_model(const std::vector<SweepReading>& sweep,
                                             const IrRayFitOptions& options,
                                             const std::string& origin) {
  std::vector<IrFold> folds;
  for (const SweepSplit split : {SweepSplit::repeats, SweepSplit::cells}) {
    for (int half = 0; half < 2; ++half) {
      const IrRayFit f = fit_ray_model(split_sweep(sweep, split, half), options, origin);
      const IrEvaluation ev = evaluate_ray_model(f.model, options.rays_per_sensor,
                                                 split_sweep(sweep, split, 1 - half), origin);
      folds.push_back({split, half, ev.rms_counts, ev.noise_floor_counts, ev.per_sensor_rms_counts,
                       ev.per_sensor_noise_floor_counts, f.model});
    }
  }
  return folds;
}

std::string to_string(SweepSplit split) {
  return split == SweepSplit::repeats ? "repeats" : "cells";
}

}  // namespace foresight
