#include "sim/kinematic_simulator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "foresight/error.hpp"
#include "foresight/geometry.hpp"
#include "foresight/rng.hpp"
#include "sim/bullet/ir_sensors.hpp"

namespace foresight {

void require_ray_calibration(const Scene& scene) {
  if (scene.fidelity.sensor == SensorModel::ray && !scene.calibration.has_ir_ray)
    throw InputError::in_file(scene.calibration.source,
                              "fidelity " + scene.fidelity.name +
                                  " uses the ray IR model, but this calibration has no ir_ray "
                                  "section (fit one with `foresight calibrate ir`, or use "
                                  "--fidelity minimal)");
}

KinematicSimulator::KinematicSimulator(const Scene& scene) : scene_(scene) {
  const Fidelity& f = scene.fidelity;
  if (f.dynamics != Dynamics::kinematic)
    throw InputError("fidelity " + f.name + " (" + to_string(f.dynamics) +
                     " dynamics) is not a kinematic model");
  validate(f, "fidelity " + f.name);
  if (f.sensor == SensorModel::lookup && !scene.arena.obstacles.empty())
    throw InputError::in_file(
        scene.arena.source, "fidelity " + f.name + " cannot represent obstacles (this arena has " +
                                std::to_string(scene.arena.obstacles.size()) + ", the first '" +
                                scene.arena.obstacles.front().name +
                                "'): its lookup sensors see only the wall circle; use "
                                "--fidelity raycast or dynamic");
  require_circular_wall(scene.arena, f.name);
  require_ray_calibration(scene);
  wheels_ = effective_wheels(scene.robot, scene.calibration);
  free_radius_m_ = scene.arena.radius_m - scene.robot.body_radius_m;
  if (!(free_radius_m_ > 0.0))
    throw InputError::in_file(scene.arena.source, "the arena is smaller than the robot");
  double mount_radius = 0.0, reach = 0.0;
  for (int i = 0; i < kIrSensorCount; ++i) {
    mount_radius = std::max(mount_radius, std::hypot(scene.robot.ir[i].x_m, scene.robot.ir[i].y_m));
    reach = std::max(reach, scene.calibration.ir_lookup.sensors[i].max_distance_m());
  }
  far_radius_m_ = scene.arena.radius_m - mount_radius - reach;
  for (int i = 0; i < kIrSensorCount; ++i) {
    mount_cos_[i] = std::cos(scene.robot.ir[i].heading_rad);
    mount_sin_[i] = std::sin(scene.robot.ir[i].heading_rad);
  }
  steps_per_control_ = steps_per_control_period(f);
  if (f.sensor == SensorModel::ray) {
    obstacles_ = obstacle_footprints(scene.arena, scene.robot.body_height_m, f.name);
    rays_ = std::make_unique<IrSensors>(
        scene,
        std::make_shared<Scenery>(scene.arena, &scene.calibration.ir_ray, scene.calibration.source,
                                  ray_origins(scene.robot, Dynamics::kinematic)));
  }
}

KinematicSimulator::~KinematicSimulator() = default;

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
  for (const ObstacleFootprint& o : obstacles_) {
    double nx, ny;
    if (o.distance(pose.x_m, pose.y_m, nx, ny) < scene_.robot.body_radius_m - 1e-9) {
      std::ostringstream s;
      s << "start pose (" << pose.x_m << ", " << pose.y_m << ") m overlaps obstacle '" << o.name
        << "'";
      throw InputError(s.str());
    }
  }
}

void KinematicSimulator::read_lookup_sensors(const Pose2& pose, Rng& rng,
                                             ProximityReadings& out) const {
  const IrLookupModel& lookup = scene_.calibration.ir_lookup;
  const bool noise = scene_.fidelity.reading_noise;
  const double radius = scene_.arena.radius_m;
  const double rho2 = pose.x_m * pose.x_m + pose.y_m * pose.y_m;
  const bool far = far_radius_m_ > 0.0 && rho2 < far_radius_m_ * far_radius_m_;
  const double c = std::cos(pose.theta_rad), s = std::sin(pose.theta_rad);
  // One 64-bit draw gives the noise of two sensors (uniform in [-a, a), 32 bits each).
  static_assert(kIrSensorCount % 2 == 0, "sensor noise is drawn in pairs");
  std::array<double, kIrSensorCount> u;
  for (int i = 0; i < kIrSensorCount; i += 2) rng.uniform01_pair(u[i], u[i + 1]);
  for (int i = 0; i < kIrSensorCount; ++i) {
    const IrLookupTable& table = lookup.sensors[i];
    const double reach = table.max_distance_m();
    double d = reach;
    if (!far) {
      const IrMount& m = scene_.robot.ir[i];
      const double px = pose.x_m + c * m.x_m - s * m.y_m;
      const double py = pose.y_m + s * m.x_m + c * m.y_m;
      // The axis direction by angle addition with the mount's precomputed cos and sin.
      const double ux = c * mount_cos_[i] - s * mount_sin_[i];
      const double uy = s * mount_cos_[i] + c * mount_sin_[i];
      // The wall is beyond the table's reach when the point `reach` along the axis is still
      // inside the circle (which is convex); only then is the exact distance needed.
      const double qx = px + reach * ux, qy = py + reach * uy;
      if (qx * qx + qy * qy >= radius * radius) d = ray_circle_distance(px, py, ux, uy, radius);
    }
    double r, a;
    table.sample(d, r, a);
    if (noise) r += a * (2.0 * u[i] - 1.0);
    // Round half away from zero (r >= 0 here) and clamp to the ADC range.
    out[i] = r <= 0.0 ? 0 : std::min(static_cast<int>(r + 0.5), kIrMaxReading);
  }
}

void KinematicSimulator::read_sensors(const Pose2& pose, Rng& rng, ProximityReadings& out) const {
  if (rays_)
    rays_->read(RigidTransform::planar(pose), rng, out);
  else
    read_lookup_sensors(pose, rng, out);
}

void KinematicSimulator::keep_inside(Pose2& pose) const {
  const auto wall = [&] {
    const double rho2 = pose.x_m * pose.x_m + pose.y_m * pose.y_m;
    if (rho2 > free_radius_m_ * free_radius_m_) {
      const double scale = free_radius_m_ / std::sqrt(rho2);
      pose.x_m *= scale;
      pose.y_m *= scale;
    }
  };
  wall();
  if (obstacles_.empty()) return;
  // An obstacle near the wall can push the body back out of the circle: alternate a few times.
  for (int pass = 0;
       pass < 3 && push_out_of_obstacles(obstacles_, scene_.robot.body_radius_m, pose); ++pass)
    wall();
}

Pose2 KinematicSimulator::rollout(const Pose2& start, std::int64_t control_steps,
                                  std::uint64_t seed, std::uint64_t stream,
                                  std::vector<TraceRow>* trace) const {
  const Controller& controller = *scene_.controller;
  const double dt = scene_.fidelity.dt_s;
  const double refresh_hz = scene_.fidelity.sensor_refresh_hz;
  Rng rng(seed, stream);
  MotorResponse motor(scene_.calibration.motor, scene_.fidelity.wheel_noise, dt);
  Pose2 pose = start;
  ProximityReadings ir{};
  std::int64_t last_refresh = -1;
  for (std::int64_t k = 0; k < control_steps; ++k) {
    const std::int64_t refresh = sensor_refresh_index(k, refresh_hz);
    if (refresh != last_refresh) {
      read_sensors(pose, rng, ir);
      last_refresh = refresh;
    }
    const WheelCommand cmd = apply_fault(controller.step(ir), scene_.fault);
    motor.set_command(cmd, rng);
    for (int j = 0; j < steps_per_control_; ++j) {
      motor.advance();
      double v, w;
      body_velocity(wheels_, motor.left_rad_s(), motor.right_rad_s(), v, w);
      advance_arc(pose, v, w, dt);
      keep_inside(pose);
    }
    if (trace != nullptr) trace->push_back({k + 1, pose, ir, cmd});
  }
  return pose;
}

}  // namespace foresight
