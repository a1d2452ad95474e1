#include "rollout/ir_sensors.hpp"

#include <algorithm>
#include <cmath>

#include "core/rng.hpp"
#include "foresight/core/error.hpp"

namespace foresight {

RayOrigins ray_origins(const RobotModel& robot, Dynamics dynamics) {
  RayOrigins o{INFINITY, -INFINITY};
  if (dynamics == Dynamics::kinematic) {
    for (const IrMount& m : robot.ir) {
      o.z_min_m = std::min(o.z_min_m, m.z_m);
      o.z_max_m = std::max(o.z_max_m, m.z_m);
    }
    return o;
  }
  double reach = 0.0;
  for (const auto& v : robot.body_mesh.vertices_m)
    reach = std::max(reach, std::hypot(v[0], v[1], v[2] - robot.wheel_axle_height_m));
  for (const IrMount& m : robot.ir)
    reach = std::max(reach, std::hypot(m.x_m, m.y_m, m.z_m - robot.wheel_axle_height_m));
  return {0.0, robot.wheel_axle_height_m + reach};
}

void require_ray_calibration(const Scene& scene) {
  if (scene.fidelity.sensor == SensorModel::ray && !scene.calibration.has_ir_ray) {
    throw InputError::in_file(scene.calibration.source,
                              "fidelity " + scene.fidelity.name +
                                  " uses the ray IR model, but this calibration has no ir_ray "
                                  "section (fit one with `foresight calibrate ir`, or use "
                                  "the minimal fidelity)");
  }
}

IrSensors::IrSensors(const Scene& scene, std::shared_ptr<const RayCaster> scenery, bool skip_empty)
    : scenery_(std::move(scenery)),
      lookup_(scene.fidelity.sensor == SensorModel::lookup),
      noise_(scene.fidelity.reading_noise),
      skip_empty_(skip_empty),
      planar_(scene.fidelity.dynamics == Dynamics::kinematic),
      rays_(lookup_ ? 1 : std::clamp(scene.fidelity.rays_per_sensor, 1, kMaxRaysPerSensor)),
      range_m_(0.0) {
  for (int i = 0; i < kIrSensorCount; ++i) {
    Sensor& s = sensors_[i];
    const IrMount& m = scene.robot.ir[i];
    s.position_m = {m.x_m, m.y_m, m.z_m};
    if (lookup_) {
      s.table = scene.calibration.ir_lookup.sensors[i];
      s.direction.push_back({std::cos(m.heading_rad), std::sin(m.heading_rad), 0.0});
      range_m_ = std::max(range_m_, s.table.max_distance_m());
      continue;
    }
    s.ray = scene.calibration.ir_ray.sensors[i];
    s.fan = make_ray_fan(s.ray, rays_);
    for (double a : s.fan.angle_rad)
      s.direction.push_back({std::cos(m.heading_rad + a), std::sin(m.heading_rad + a), 0.0});
    range_m_ = scene.calibration.ir_ray.max_range_m;
  }
}

std::uint64_t IrSensors::cast_rays(const RigidTransform& X_WB, int i, RayHit* hits,
                                   const ShellCircles* shells) const {
  const Sensor& s = sensors_[i];
  const double range = lookup_ ? s.table.max_distance_m() : range_m_;
  const Vec3 from = X_WB.apply(s.position_m);
  const int n = static_cast<int>(s.direction.size());
  std::array<Vec3, kMaxRaysPerSensor> directions;
  if (planar_) {
    // X_WB turns only about the vertical and the rays are horizontal: rotate() without its
    // products by zero (the same values).
    const double c = X_WB.rotation[0][0], sn = X_WB.rotation[1][0];
    for (int j = 0; j < n; ++j) {
      const Vec3& d = s.direction[j];
      directions[j] = {c * d[0] - sn * d[1], sn * d[0] + c * d[1], 0.0};
    }
  } else {
    for (int j = 0; j < n; ++j) directions[j] = X_WB.rotate(s.direction[j]);
  }
  if (skip_empty_) {
    scenery_->cast_fan(from, directions.data(), n, range, hits);
  } else {
    for (int j = 0; j < n; ++j) hits[j] = scenery_->cast(from, directions[j], range);
  }
  if (shells == nullptr) return 0;
  return see_shells(*shells, from, directions.data(), n, range, planar_, hits);
}

double IrSensors::mean_reading(const RigidTransform& X_WB, int i) const {
  std::array<RayHit, kMaxRaysPerSensor> hits;
  cast_rays(X_WB, i, hits.data());
  const Sensor& s = sensors_[i];
  if (lookup_)
    return s.table.reading_at(hits[0].hit ? hits[0].distance_m : s.table.max_distance_m());
  return mean_ray_reading(s.ray, s.fan, hits.data());
}

void IrSensors::mean_readings(const RigidTransform& X_WB,
                              std::array<double, kIrSensorCount>& out) const {
  for (int i = 0; i < kIrSensorCount; ++i) out[i] = mean_reading(X_WB, i);
}

void IrSensors::read(const RigidTransform& X_WB, Rng& rng, ProximityReadings& out,
                     const std::array<double, kIrSensorCount>* gains,
                     const ShellCircles* shells) const {
  std::array<RayHit, kMaxRaysPerSensor> hits;
  // The reflected part of a reading, above what the sensor reads with nothing in range, scaled
  // by the sensor's gain (rollout_draw.hpp).
  const auto scaled = [gains](int i, double mean, double far) {
    return gains == nullptr ? mean : far + (*gains)[i] * (mean - far);
  };
  for (int i = 0; i < kIrSensorCount; ++i) {
    const Sensor& s = sensors_[i];
    const std::uint64_t on_shell = cast_rays(X_WB, i, hits.data(), shells);
    if (lookup_) {
      // As the minimal model: the table at the distance (a shell's through
      // shell_lookup_reading), uniform noise of the table's width.
      const double d = hits[0].hit ? hits[0].distance_m : s.table.max_distance_m();
      const double far = s.table.reading_at(s.table.max_distance_m());
      double mean = s.table.reading_at(d), half_width = s.table.noise_at(d);
      if (on_shell != 0)
        shell_lookup_reading(hits[0].reflectance, far, s.table.noise_at(s.table.max_distance_m()),
                             mean, half_width);
      double r = scaled(i, mean, far);
      if (noise_) r += rng.uniform_symmetric(half_width);
      out[i] = std::clamp(static_cast<int>(std::lround(r)), 0, kIrMaxReading);
    } else {
      const double mean =
          scaled(i, mean_ray_reading(s.ray, s.fan, hits.data()), s.ray.offset_counts);
      out[i] = noisy_ray_reading(s.ray, mean, noise_, rng);
    }
  }
}

}  // namespace foresight
