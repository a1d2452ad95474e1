#include "foresight/calibrate/refit.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <utility>

#include "foresight/core/error.hpp"
#include "foresight/model/fidelity.hpp"
#include "foresight/track/onboard_log.hpp"
#include "foresight/track/tracked_pose.hpp"
#include "foresight/track/tracking_noise.hpp"

namespace foresight {

IrModels parse_ir_models(const std::string& text) {
  if (text == "lookup") return IrModels::lookup;
  if (text == "ray") return IrModels::ray;
  if (text == "both") return IrModels::both;
  throw FieldError("model", "expected lookup, ray or both, got '" + text + "'");
}

IrRefit refit_ir(const std::vector<SweepReading>& sweep, const IrRefitOptions& options,
                 Calibration base, const std::string& origin) {
  if (options.rays_per_sensor < 0 || options.rays_per_sensor > 64) {
    throw FieldError("rays_per_sensor", "must be in [0, 64] (0: the raycast preset's)");
  }
  IrRefit out;
  out.calibration = std::move(base);
  Calibration& c = out.calibration;
  if (options.models != IrModels::ray) {
    c.ir_lookup = fit_lookup_model(sweep, options.surface, options.pooled, origin);
    out.lookup = evaluate_lookup_model(c.ir_lookup, face_on_readings(sweep, options.surface));
  }
  if (options.models != IrModels::lookup) {
    IrRayFitOptions& fo = out.ray_options;
    fo.rays_per_sensor = options.rays_per_sensor > 0 ? options.rays_per_sensor
                                                     : fidelity_preset("raycast").rays_per_sensor;
    if (c.has_ir_ray) fo.max_range_m = c.ir_ray.max_range_m;
    out.ray = fit_ray_model(sweep, fo, origin);
    c.ir_ray = out.ray->model;
    c.has_ir_ray = true;
  }
  return out;
}

std::vector<MotionRun> load_motion_runs(const std::vector<std::string>& tracking,
                                        const std::vector<std::string>& onboard,
                                        const std::string& body, UpAxis up) {
  if (tracking.empty()) throw FieldError("tracking", "must name at least one run");
  if (tracking.size() != onboard.size()) {
    throw FieldError("onboard", "must name as many files as the tracking (" +
                                    std::to_string(tracking.size()) + " and " +
                                    std::to_string(onboard.size()) + "), paired in order");
  }
  std::vector<MotionRun> runs;
  for (std::size_t i = 0; i < tracking.size(); ++i) {
    MotionRun run{load_robot_track(tracking[i], body, up, TrackingCalibration{}),
                  read_onboard_log(onboard[i])};
    check_matching_logs(run.pivot_track, run.log);
    runs.push_back(std::move(run));
  }
  return runs;
}

MotionRefit refit_motion(const std::vector<MotionRun>& runs, const RobotModel& nominal,
                         const Arena& arena, Calibration base, const std::string& origin) {
  MotionRefit out{std::move(base), {}};
  Calibration& c = out.calibration;
  out.fit = fit_motion(runs, nominal, c.motor, arena.radius_m - nominal.body_radius_m,
                       MotionFitOptions{}, origin);
  c.wheels = out.fit.wheels;
  c.motor.lag_time_constant_s = out.fit.lag_time_constant_s;
  c.motor.wheel_speed_noise_steps_s = out.fit.wheel_speed_noise_steps_s;
  c.tracking = out.fit.pivot;
  return out;
}

namespace {

/// The tracking's noise, pooled over every run (each weighted by its second differences).
void pool_tracking_noise(const std::vector<LabelledTrack>& runs, SpreadCalibration& spread) {
  double position_sum = 0.0, heading_sum = 0.0;
  long count = 0;
  for (const LabelledTrack& r : runs) {
    const TrackingNoise n = estimate_tracking_noise(r.track);
    position_sum += double(n.second_differences) * n.position_sd_m * n.position_sd_m;
    heading_sum += double(n.second_differences) * n.heading_sd_rad * n.heading_sd_rad;
    count += n.second_differences;
  }
  if (count == 0) throw FieldError("runs", "no run holds three equally spaced frames");
  spread.tracking_position_sd_m = std::sqrt(position_sum / double(count));
  spread.tracking_heading_sd_rad = std::sqrt(heading_sum / double(count));
}

}  // namespace

SpreadRefit refit_spread(const Scene& scene, const std::vector<LabelledTrack>& runs,
                         std::size_t repeats, const SpreadRefitOptions& options,
                         const std::string& origin, const std::string& repeats_origin) {
  // The repeats' starts (after the other runs) give the placed start's spread.
  std::vector<Pose2> starts;
  for (std::size_t i = runs.size() - std::min(repeats, runs.size()); i < runs.size(); ++i) {
    const PoseAtTime at0 = pose_at(runs[i].track, 0.0, options.max_gap_s);
    if (at0.available) starts.push_back(at0.pose);
  }
  SpreadRefit refit;
  refit.calibration = scene.calibration;
  SpreadCalibration& spread = refit.calibration.spread;
  spread.present = true;
  pool_tracking_noise(runs, spread);
  if (starts.size() >= 3) {
    const auto placed = placed_start_spread(starts, spread.tracking_position_sd_m,
                                            spread.tracking_heading_sd_rad, repeats_origin);
    spread.placed_start_position_sd_m = placed[0];
    spread.placed_start_heading_sd_rad = placed[1];
  }
  SpreadSettings settings = spread_settings(spread, options.samples, options.seed, options.threads);
  settings.wheel_gain_time_s = options.wheel_gain_time_s;
  const std::vector<SpreadWindow> windows =
      healthy_windows(runs, options.periods_s, options.max_gap_s);
  Scene fitted = scene;
  fitted.calibration = refit.calibration;
  if (options.tail_dof) {
    settings.tail_dof = *options.tail_dof;
    refit.fit.fit = fit_spread(fitted, windows, settings, origin);
  } else {
    refit.fit =
        fit_spread_and_tail(fitted, windows, settings,
                            {std::begin(kTailDofCandidates), std::end(kTailDofCandidates)}, origin);
  }
  spread.process[scene.fidelity.preset] = refit.fit.fit.best.noise;
  refit.without_process_noise = evaluate_spread(fitted, ProcessNoise{}, windows, settings);
  return refit;
}

}  // namespace foresight
