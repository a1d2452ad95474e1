// Evaluating the motion model on tracked runs (see calibrate/motion_evaluation.hpp).
#include "calibrate/motion_evaluation.hpp"

#include <cmath>

#include "core/checks.hpp"
#include "foresight/core/error.hpp"
#include "foresight/predict/predictor.hpp"
#include "foresight/track/tracked_pose.hpp"

namespace foresight {
namespace {

/// The point the tracking system would see at each endpoint.
std::vector<Pose2> tracked_points(const Prediction& p, const TrackingCalibration& pivot) {
  std::vector<Pose2> seen;
  seen.reserve(p.endpoints.size());
  for (const Pose2& e : p.endpoints) seen.push_back(pivot_pose_from_robot(e, pivot));
  return seen;
}

std::array<double, 2> mean_position(const std::vector<Pose2>& poses) {
  std::array<double, 2> m{0.0, 0.0};
  for (const Pose2& e : poses) m[0] += e.x_m, m[1] += e.y_m;
  m[0] /= double(poses.size());
  m[1] /= double(poses.size());
  return m;
}

/// The observation noise's seed of run r at horizon h: apart from the rollouts' streams.
constexpr std::uint64_t kObservationSeedMask = 0x6f62736572766564ULL;  // "observed"

}  // namespace

void use_tracking_noise(MotionEvaluationSettings& settings, const SpreadCalibration& spread) {
  if (spread.present && spread.tracking_position_sd_m > 0.0) {
    settings.start_position_sd_m = spread.tracking_position_sd_m;
    settings.start_heading_sd_rad = spread.tracking_heading_sd_rad;
    settings.observation_sd_m = spread.tracking_position_sd_m;
  }
}

MotionEvaluation evaluate_motion(const Simulator& simulator,
                                 const std::vector<RobotTrack>& pivot_tracks,
                                 const TrackingCalibration& pivot,
                                 const MotionEvaluationSettings& settings) {
  if (settings.horizons_s.empty()) throw FieldError("horizons_s", "must name at least one horizon");
  require_max_gap(settings.max_gap_s);
  require_in_open_closed("observation_sd_m", settings.observation_sd_m, 0.0, 1.0, "m");
  if (settings.samples < 3) throw FieldError("samples", "must be at least 3 to give a spread");
  MotionEvaluation out;
  std::vector<std::vector<double>> errors(settings.horizons_s.size());
  std::vector<std::vector<ForecastScore>> scores(settings.horizons_s.size());
  for (const RobotTrack& tracked : pivot_tracks) {
    RobotTrack centre = tracked;  // each frame moved to the robot centre, as loading would
    for (Pose2& pose : centre.pose) pose = robot_pose_from_pivot(pose, pivot);
    const PoseAtTime start = pose_at(centre, 0.0, settings.max_gap_s);
    if (!start.available)
      throw InputError::in_file(tracked.source, "no tracked pose at t = 0 s: " + start.reason);
    MotionRunEvaluation run;
    run.tracking = tracked.source;
    run.start = start.pose;
    for (std::size_t h = 0; h < settings.horizons_s.size(); ++h) {
      const PoseAtTime seen = pose_at(tracked, settings.horizons_s[h], settings.max_gap_s);
      if (!seen.available)
        throw InputError::in_file(tracked.source, "no tracked pose at the horizon: " + seen.reason);
      PredictionRequest request{run.start, settings.horizons_s[h], settings.samples, settings.seed,
                                settings.threads};
      request.start_position_sd_m = settings.start_position_sd_m;
      request.start_heading_sd_rad = settings.start_heading_sd_rad;
      request.start_moving = true;  // tracked during a run: already driving
      const std::vector<Pose2> points = tracked_points(predict(simulator, request), pivot);
      MotionEndpoint e;
      e.horizon_s = settings.horizons_s[h];
      e.predicted_mean_m = mean_position(points);
      e.observed_m = {seen.pose.x_m, seen.pose.y_m};
      e.error_m = std::hypot(e.predicted_mean_m[0] - e.observed_m[0],
                             e.predicted_mean_m[1] - e.observed_m[1]);
      e.score = score_forecast(points, e.observed_m, settings.observation_sd_m,
                               settings.seed ^ kObservationSeedMask ^ (out.runs.size() << 8 | h));
      errors[h].push_back(e.error_m);
      scores[h].push_back(e.score);
      run.horizons.push_back(e);
    }
    out.runs.push_back(std::move(run));
  }
  for (std::size_t h = 0; h < settings.horizons_s.size(); ++h) {
    double sum = 0.0, sum_sq = 0.0;
    for (const double e : errors[h]) sum += e, sum_sq += e * e;
    const double n = double(errors[h].size());
    out.horizons.push_back(
        {settings.horizons_s[h], sum / n, std::sqrt(sum_sq / n), summarise_forecasts(scores[h])});
  }
  return out;
}

}  // namespace foresight
