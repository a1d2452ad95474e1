// Synthetic labelled runs (see sim/synthetic_run.hpp).
#include "sim/synthetic_run.hpp"

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "foresight/core/error.hpp"
#include "foresight/sim/make_simulator.hpp"

namespace foresight {

namespace {

bool writable_name(const std::string& name) {
  return !name.empty() && name.find_first_of(",\"\r\n") == std::string::npos;
}

/// The robot centre's pose at time t_s, between the trace's control steps (start at t = 0).
Pose2 pose_at(const Pose2& start, const std::vector<TraceRow>& trace, double t_s) {
  const double steps = t_s / kControlPeriodS;
  const auto k = static_cast<std::size_t>(std::floor(steps + 1e-9));
  if (k >= trace.size()) return trace.empty() ? start : trace.back().pose;
  const Pose2& a = k == 0 ? start : trace[k - 1].pose;
  const Pose2& b = trace[k].pose;
  const double u = std::max(0.0, steps - double(k));
  return {a.x_m + u * (b.x_m - a.x_m), a.y_m + u * (b.y_m - a.y_m),
          wrap_angle(a.theta_rad + u * wrap_angle(b.theta_rad - a.theta_rad))};
}

/// A sample of a body at floor pose (x, y, yaw) and `height_m`, in Motive's Y-up frame.
TrackedSample y_up_sample(long frame, double t_s, double x_m, double y_m, double yaw_rad,
                          double height_m, double marker_error_m) {
  TrackedSample s;
  s.frame = frame;
  s.t_s = t_s;
  s.valid = true;
  s.x_m = x_m;
  s.y_m = height_m;
  s.z_m = -y_m;
  s.qy = std::sin(0.5 * yaw_rad);
  s.qw = std::cos(0.5 * yaw_rad);
  s.mean_marker_error_m = marker_error_m;
  return s;
}

}  // namespace

void validate(const SyntheticRunRequest& r) {
  if (!std::isfinite(r.start.x_m) || !std::isfinite(r.start.y_m) ||
      !std::isfinite(r.start.theta_rad))
    throw FieldError("start", "must be a finite pose");
  if (!(r.duration_s > 0.0 && r.duration_s <= 3600.0))
    throw FieldError("duration_s", "must be in (0, 3600] s");
  if (std::llround(r.duration_s / kControlPeriodS) < 1)
    throw FieldError("duration_s", "must be at least one 10 ms control step");
  if (!(r.tracking_rate_hz > 0.0 && r.tracking_rate_hz <= 1000.0))
    throw FieldError("tracking_rate_hz", "must be in (0, 1000] Hz");
  if (!(r.dropout_rate >= 0.0 && r.dropout_rate < 1.0))
    throw FieldError("dropout_rate", "must be in [0, 1)");
  if (!writable_name(r.take_name))
    throw FieldError("take_name", "must be a name without commas, quotes or line breaks, got '" +
                                      r.take_name + "'");
  if (!writable_name(r.body) || r.body == "arena")
    throw FieldError("body",
                     "must be a name other than 'arena' without commas, quotes or line "
                     "breaks, got '" +
                         r.body + "'");
  if (!(r.marker_height_m >= 0.0 && r.marker_height_m <= 1.0))
    throw FieldError("marker_height_m", "must be in [0, 1] m");
}

SyntheticRun synthesize_run(const Scene& scene, const SyntheticRunRequest& request) {
  validate(request);
  SyntheticRun run;
  run.trace =
      rollout_trace(*make_simulator(scene), request.start, request.duration_s, request.seed);

  // The on-board log: what the controller read and gave at each step.
  OnboardLog& log = run.onboard;
  for (const TraceRow& row : run.trace) {
    log.t_s.push_back(double(row.step - 1) * kControlPeriodS);
    log.ir.push_back(row.ir);
    log.left_steps_s.push_back(row.command.left_steps_s);
    log.right_steps_s.push_back(row.command.right_steps_s);
  }

  // The tracking export.
  MotiveTake& take = run.tracking;
  take.take_name = request.take_name;
  take.export_frame_rate_hz = request.tracking_rate_hz;
  take.bodies.resize(2);
  TrackedBody &arena = take.bodies[0], &robot = take.bodies[1];
  arena.name = "arena";
  arena.id = "5C1D04E2A7B311E2B1F1AF0B2D3C4E01";
  robot.name = request.body;
  robot.id = "5C1D04E3A7B311E2B1F1AF0B2D3C4E01";
  const double duration_s = double(run.trace.size()) * kControlPeriodS;
  const auto frames = static_cast<long>(std::floor(duration_s * request.tracking_rate_hz + 1e-6));
  arena.samples.reserve(std::size_t(frames) + 1);
  robot.samples.reserve(std::size_t(frames) + 1);
  const double sd_m = scene.calibration.spread.tracking_position_sd_m;
  const double sd_rad = scene.calibration.spread.tracking_heading_sd_rad;
  const double pivot_x = scene.calibration.tracking.pivot_x_m;
  const double pivot_y = scene.calibration.tracking.pivot_y_m;
  Rng rng(request.seed, kRecordingStream);
  for (long f = 0; f <= frames; ++f) {
    const double t_s = double(f) / request.tracking_rate_hz;
    // Every draw of the frame, in this order, whatever is kept.
    const double arena_x = sd_m * rng.normal(), arena_y = sd_m * rng.normal();
    const double arena_error = std::abs(sd_m * rng.normal());
    const double dx = sd_m * rng.normal(), dy = sd_m * rng.normal(), dh = sd_rad * rng.normal();
    const double robot_error = std::abs(sd_m * rng.normal());
    const bool dropped = rng.uniform01() < request.dropout_rate;
    arena.samples.push_back(y_up_sample(f, t_s, arena_x, arena_y, 0.0, 0.0, arena_error));
    const Pose2 p = pose_at(request.start, run.trace, t_s);
    const double c = std::cos(p.theta_rad), s = std::sin(p.theta_rad);
    TrackedSample sample = y_up_sample(
        f, t_s, p.x_m + c * pivot_x - s * pivot_y + dx, p.y_m + s * pivot_x + c * pivot_y + dy,
        wrap_angle(p.theta_rad + dh), request.marker_height_m, robot_error);
    if (dropped) sample = TrackedSample{f, t_s};
    robot.samples.push_back(sample);
  }
  return run;
}

}  // namespace foresight
