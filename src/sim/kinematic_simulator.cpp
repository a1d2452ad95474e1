#include "sim/kinematic_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "foresight/error.hpp"
#include "foresight/geometry.hpp"
#include "foresight/rng.hpp"

namespace foresight {
namespace {

/// sin(x)/x, by its series for the small angles of one step (exact to double precision for
/// |x| < 0.05) and directly otherwise.
double sinc(double x) {
  const double x2 = x * x;
  if (x2 < 2.5e-3) return 1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0));
  return std::sin(x) / x;
}

}  // namespace

KinematicSimulator::KinematicSimulator(const Scene& scene) : scene_(scene) {
  const Fidelity& f = scene.fidelity;
  if (f.dynamics != Dynamics::kinematic || f.sensor != SensorModel::lookup)
    throw InputError("fidelity " + f.name + " (" + to_string(f.dynamics) + ", " +
                     to_string(f.sensor) + ") is not the kinematic lookup model");
  validate(f, "fidelity " + f.name);
  rad_per_step_ = 2.0 * M_PI / scene.calibration.motor.steps_per_revolution;
  free_radius_m_ = scene.arena.radius_m - scene.robot.body_radius_m;
  if (!(free_radius_m_ > 0.0))
    throw InputError::in_file(scene.arena.source, "the arena is smaller than the robot");
  double mount_radius = 0.0, reach = 0.0;
  for (int i = 0; i < kIrSensorCount; ++i) {
    mount_radius = std::max(mount_radius, std::hypot(scene.robot.ir[i].x_m, scene.robot.ir[i].y_m));
    reach = std::max(reach, scene.calibration.ir_lookup.sensors[i].max_distance_m());
  }
  far_radius_m_ = scene.arena.radius_m - mount_radius - reach;
  steps_per_control_ = steps_per_control_period(f);
}

void KinematicSimulator::check_start(const Pose2& pose) const {
  if (!std::isfinite(pose.x_m) || !std::isfinite(pose.y_m) || !std::isfinite(pose.theta_rad))
    throw InputError("start pose is not finite");
  const double rho = std::hypot(pose.x_m, pose.y_m);
  if (rho > free_radius_m_ + 1e-9) {
    std::ostringstream s;
    s << "start pose (" << pose.x_m << ", " << pose.y_m << ") m is outside the arena: the robot "
      << "centre must lie within " << free_radius_m_ << " m of the arena centre";
    throw InputError(s.str());
  }
}

void KinematicSimulator::read_sensors(const Pose2& pose, Rng& rng, ProximityReadings& out) const {
  const IrLookupModel& lookup = scene_.calibration.ir_lookup;
  const bool noise = scene_.fidelity.reading_noise;
  const bool far = std::hypot(pose.x_m, pose.y_m) < far_radius_m_;
  const double c = std::cos(pose.theta_rad), s = std::sin(pose.theta_rad);
  for (int i = 0; i < kIrSensorCount; ++i) {
    const IrLookupTable& table = lookup.sensors[i];
    double d = table.max_distance_m();
    if (!far) {
      const IrMount& m = scene_.robot.ir[i];
      const double px = pose.x_m + c * m.x_m - s * m.y_m;
      const double py = pose.y_m + s * m.x_m + c * m.y_m;
      const double a = pose.theta_rad + m.heading_rad;
      d = ray_circle_distance(px, py, std::cos(a), std::sin(a), scene_.arena.radius_m);
    }
    double r = table.reading_at(d);
    if (noise) r += rng.uniform_symmetric(table.noise_at(d));
    out[i] = std::clamp(static_cast<int>(std::lround(r)), 0, kIrMaxReading);
  }
}

Pose2 KinematicSimulator::rollout(const Pose2& start, std::int64_t control_steps, std::uint64_t seed,
                                  std::uint64_t stream, std::vector<TraceRow>* trace) const {
  const RobotModel& robot = scene_.robot;
  const MotorCalibration& motor = scene_.calibration.motor;
  const Controller& controller = *scene_.controller;
  const double dt = scene_.fidelity.dt_s;
  const double wheel_noise = scene_.fidelity.wheel_noise ? motor.wheel_speed_noise_steps_s : 0.0;
  const double r = robot.wheel_radius_m, b = robot.wheel_separation_m;
  Rng rng(seed, stream);
  Pose2 pose = start;
  ProximityReadings ir{};
  const double refresh_hz = scene_.fidelity.sensor_refresh_hz;
  std::int64_t last_refresh = -1;
  for (std::int64_t k = 0; k < control_steps; ++k) {
    // The sensors refresh at instants j / refresh_hz; the controller sees the latest refresh.
    const std::int64_t refresh =
        refresh_hz > 0.0 ? static_cast<std::int64_t>(std::floor(double(k) * kControlPeriodS * refresh_hz + 1e-9)) : k;
    if (refresh != last_refresh) {
      read_sensors(pose, rng, ir);
      last_refresh = refresh;
    }
    const WheelCommand cmd = apply_fault(controller.step(ir), scene_.fault);
    const double lim = motor.max_speed_steps_s;
    const double wl = std::clamp(cmd.left_steps_s + rng.uniform_symmetric(wheel_noise), -lim, lim) * rad_per_step_;
    const double wr = std::clamp(cmd.right_steps_s + rng.uniform_symmetric(wheel_noise), -lim, lim) * rad_per_step_;
    const double v = r * (wl + wr) / 2.0, w = r * (wr - wl) / b;
    for (int j = 0; j < steps_per_control_; ++j) {
      const double half = w * dt / 2.0;
      const double chord = v * dt * sinc(half);
      pose.x_m += chord * std::cos(pose.theta_rad + half);
      pose.y_m += chord * std::sin(pose.theta_rad + half);
      pose.theta_rad += 2.0 * half;
      if (pose.theta_rad > M_PI) pose.theta_rad -= 2.0 * M_PI;
      if (pose.theta_rad <= -M_PI) pose.theta_rad += 2.0 * M_PI;
      const double rho = std::hypot(pose.x_m, pose.y_m);
      if (rho > free_radius_m_) {
        pose.x_m *= free_radius_m_ / rho;
        pose.y_m *= free_radius_m_ / rho;
      }
    }
    if (trace != nullptr) trace->push_back({k + 1, pose, ir, cmd});
  }
  return pose;
}

}  // namespace foresight
