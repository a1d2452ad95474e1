#pragma once
/// \file How well a calibration's motion model predicts tracked runs it may not have been fitted
/// to: each run predicted from its own tracked start, and the mean of the rollouts' tracked
/// points (the pivot the tracking system follows) compared with where the tracking saw it.
///
/// For run r and horizon T: the start is the robot centre at t = 0 (the tracked pivot moved to
/// the centre with the calibration's pivot); N rollouts predict the pose at T; each endpoint's
/// pivot is X_WB(endpoint) p_B; the endpoint error is
///     e_rT = |mean over rollouts of the pivot - tracked pivot at T|   (metres).
/// The rollouts start from the tracked start with its uncertainty, and their pivots as a
/// distribution are scored against the tracked pivot (forecast_score.hpp: Mahalanobis distance,
/// p-value, log and energy score) with the tracking's noise; per horizon, the coverage of the
/// 50/90/99 % regions and the mean scores summarise them.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "foresight/model/calibration.hpp"
#include "foresight/predict/forecast_score.hpp"
#include "foresight/rollout/simulator.hpp"
#include "foresight/track/tracked_pose.hpp"

namespace foresight {

/// What to evaluate. Plain values; evaluate_motion checks them.
struct MotionEvaluationSettings {
  std::vector<double> horizons_s{15.0, 20.0};
  int samples = 100;
  double max_gap_s = 0.1;  ///< tracking gaps bridged by interpolation
  std::uint64_t seed = 1;
  int threads = 0;
  double start_position_sd_m = 0.0;  ///< the tracked start's uncertainty
  double start_heading_sd_rad = 0.0;
  double observation_sd_m = 0.25e-3;  ///< the tracking's position noise (> 0)
};

/// Takes the tracking's noise of `spread`, when it holds a positive one, as the start's
/// uncertainty (position and heading) and the observation noise of `settings`.
void use_tracking_noise(MotionEvaluationSettings& settings, const SpreadCalibration& spread);

/// One run at one horizon.
struct MotionEndpoint {
  double horizon_s = 0.0;
  std::array<double, 2> predicted_mean_m{};  ///< mean tracked point of the rollouts
  std::array<double, 2> observed_m{};        ///< the tracked point at the horizon
  double error_m = 0.0;                      ///< e_rT
  ForecastScore score;                       ///< the rollouts' pivots against the tracked one
};

/// One run.
struct MotionRunEvaluation {
  std::string tracking;                  ///< the run's source
  Pose2 start;                           ///< robot centre at t = 0
  std::vector<MotionEndpoint> horizons;  ///< one per settings.horizons_s, in order
};

/// Over all runs, per horizon.
struct MotionHorizonSummary {
  double horizon_s = 0.0;
  double endpoint_error_m = 0.0;      ///< mean of e_rT over the runs
  double endpoint_error_rms_m = 0.0;  ///< root mean square of e_rT
  ForecastSummary forecast;           ///< coverage and mean scores over the runs
};

/// The whole evaluation.
struct MotionEvaluation {
  std::vector<MotionRunEvaluation> runs;
  std::vector<MotionHorizonSummary> horizons;
};

/// Evaluates `simulator` on `pivot_tracks` (tracked runs read with a zero pivot: the tracked
/// point itself, t = 0 their start), with the tracked pivot `pivot`. Throws FieldError for bad
/// settings, InputError naming a run without a tracked pose at t = 0 or at a horizon, or with a
/// start the simulator refuses.
MotionEvaluation evaluate_motion(const Simulator& simulator,
                                 const std::vector<RobotTrack>& pivot_tracks,
                                 const TrackingCalibration& pivot,
                                 const MotionEvaluationSettings& settings);

}  // namespace foresight
