#pragma once
/// \file The predicted distribution at every instant of a horizon, not only at its end: N
/// rollouts with their traces, sampled every `step_s`. Rollout i uses stream i of the seed,
/// as predict() does, so the distribution at time t equals predict() with horizon t.
#include <array>
#include <vector>

#include "foresight/predict/predictor.hpp"

namespace foresight {

/// The predicted poses at times 0, step, 2 step, ... up to the horizon.
struct PredictionOverTime {
  std::vector<double> times_s;                ///< k * step, from 0 to the horizon
  std::vector<std::vector<Pose2>> poses;      ///< poses[k][i]: rollout i at times_s[k]
  std::vector<std::array<double, 2>> mean_m;  ///< mean position at times_s[k]
  std::vector<std::array<std::array<double, 2>, 2>> cov_m2;  ///< sample covariance at times_s[k]
  int threads_used = 1;
};

/// Runs request.samples rollouts from request.start over request.horizon_s, keeping every
/// rollout's pose each `step_s` seconds (a whole number of 10 ms control steps that divides
/// the horizon's steps). Bit-identical for any thread count. Throws InputError for a bad
/// request, a bad step or a start the simulator refuses.
PredictionOverTime predict_over_time(const Simulator& simulator, const PredictionRequest& request,
                                     double step_s);

}  // namespace foresight
