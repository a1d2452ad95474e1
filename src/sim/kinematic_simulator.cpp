#include "sim/kinematic_simulator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <utility>

#include "control/braitenberg_lanes.hpp"
#include "core/rng.hpp"
#include "foresight/core/error.hpp"
#include "rollout/ir_sensors.hpp"
#include "rollout/planar_scenery.hpp"
#include "rollout/robot_shells.hpp"
#include "rollout/rollout_draw.hpp"
#include "rollout/swarm_start.hpp"
#include "sensor/epuck_shell.hpp"
#include "sensor/ir_lookup_lanes.hpp"

namespace foresight {

KinematicSimulator::KinematicSimulator(std::shared_ptr<const Scene> shared_scene)
    : scene_(std::move(shared_scene)),
      wheels_(effective_wheels(scene_->robot, scene_->calibration)),
      velocity_(wheels_),
      motor_(scene_->calibration.motor, scene_->fidelity.wheel_noise, scene_->fidelity.dt_s),
      braitenberg_(dynamic_cast<const ObstacleAvoidanceController*>(scene_->controller.get())),
      faults_(scene_->faults.of_robot(0)),
      every_robot_faults_(scene_->faults.of_robot(kEveryRobot)),
      every_step_(!(scene_->fidelity.sensor_refresh_hz > 0.0)),
      noise_(scene_->calibration.spread.process_for(scene_->fidelity.preset)),
      ir_gains_(noise_.ir_gain_sd > 0.0),
      gains_drift_(noise_.wheel_gain_time_s > 0.0 && noise_.wheel_gain_sd > 0.0) {
  const Scene& scene = *scene_;
  const Fidelity& f = scene.fidelity;
  require_dynamics(f, Dynamics::kinematic);
  for (const Fault& fault : scene.faults.list) {
    const bool known = fault.robot == kEveryRobot ||
                       std::any_of(named_faults_.begin(), named_faults_.end(),
                                   [&](const auto& named) { return named.first == fault.robot; });
    if (!known)
      named_faults_.emplace_back(fault.robot, FaultSchedule(scene.faults.of_robot(fault.robot)));
  }
  if (f.sensor == SensorModel::lookup && !scene.arena.obstacles.empty())
    throw InputError::in_file(
        scene.arena.source, "fidelity " + f.name + " cannot represent obstacles (this arena has " +
                                std::to_string(scene.arena.obstacles.size()) + ", the first '" +
                                scene.arena.obstacles.front().name +
                                "'): its lookup sensors see only the wall circle; use "
                                "the raycast or dynamic fidelity");
  require_circular_wall(scene.arena, f.name);
  require_ray_calibration(scene);
  free_radius_m_ = scene.arena.radius_m - scene.robot.body_radius_m;
  if (!(free_radius_m_ > 0.0))
    throw InputError::in_file(scene.arena.source, "the arena is smaller than the robot");
  for (int i = 0; i < kIrSensorCount; ++i) {
    const IrMount& m = scene.robot.ir[i];
    LookupSensor& l = lookup_[i];
    const double cos_h = std::cos(m.heading_rad), sin_h = std::sin(m.heading_rad);
    l.cos_h = Splat(cos_h);
    l.sin_h = Splat(sin_h);
    l.x_m = Splat(m.x_m);
    l.y_m = Splat(m.y_m);
    l.m_dot_e_m = Splat(m.x_m * cos_h + m.y_m * sin_h);
    l.m2_m2 = Splat(m.x_m * m.x_m + m.y_m * m.y_m);
    l.table = &scene.calibration.ir_lookup.sensors[i];
    l.even = l.table->even_segments();
    const double reach_m = l.table->max_distance_m();
    lookup_reach_m_[i] = reach_m;
    l.table->sample(reach_m, reach_.far_reading[i], reach_.far_noise[i]);
    const double end_x_m = m.x_m + reach_m * cos_h, end_y_m = m.y_m + reach_m * sin_h;
    l.end_x_m = Splat(end_x_m);
    l.end_y_m = Splat(end_y_m);
    l.end2_minus_wall2_m2 =
        Splat(end_x_m * end_x_m + end_y_m * end_y_m - scene.arena.radius_m * scene.arena.radius_m);
  }
  // |x + R w| <= |x| + |w|: within R - max |w| of the centre, every end of reach is inside
  // the wall. The micrometre margin keeps the rounding of the sensors' own test (about 1e-16 m^2)
  // from ever disagreeing with this one.
  double reach_radius_m = 0.0;
  for (const LookupSensor& l : lookup_)
    reach_radius_m = std::max(reach_radius_m, std::hypot(l.end_x_m.value(), l.end_y_m.value()));
  const double inner_m = scene.arena.radius_m - reach_radius_m - 1e-6;
  if (inner_m > 0.0) reach_.all_beyond_radius2_m2 = inner_m * inner_m;
  // A shell is out of sight when no point of any sensor's ray (from its mount to the end of its
  // reach: within max(|m|, |w|) of the centre, or |m| + the rays' range) comes within its radius.
  double mount_m = 0.0;
  for (const IrMount& m : scene.robot.ir) mount_m = std::max(mount_m, std::hypot(m.x_m, m.y_m));
  lookup_sees_m_ = std::max(mount_m, reach_radius_m) + kEpuckShellRadiusM + 1e-6;
  rays_see_m_ = mount_m + scene.calibration.ir_ray.max_range_m + kEpuckShellRadiusM + 1e-6;
  // A calibration without the shell's reflectance runs robots alone (require_shell_reflectance).
  try {
    shell_reflectance_ = shell_reflectance(scene.calibration, f.sensor);
    has_shell_reflectance_ = true;
  } catch (const InputError&) {
    has_shell_reflectance_ = false;
  }
  steps_per_control_ = steps_per_control_period(f);
#if FORESIGHT_HAS_AVX2_LANES
  avx2_ = cpu_has_avx2();
#endif
  if (f.sensor == SensorModel::ray) {
    obstacles_ = obstacle_footprints(scene.arena, scene.robot.body_height_m, f.name);
    // Planar motion casts horizontal rays from the mounting heights: the arena cut at them.
    std::vector<double> heights_m;
    for (const IrMount& m : scene.robot.ir) heights_m.push_back(m.z_m);
    rays_ = std::make_unique<IrSensors>(
        scene, std::make_shared<PlanarScenery>(scene.arena, &scene.calibration.ir_ray,
                                               scene.calibration.source, heights_m));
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
    if (o.distance(pose.x_m, pose.y_m, nx, ny) < scene_->robot.body_radius_m - 1e-9) {
      std::ostringstream s;
      s << "start pose (" << pose.x_m << ", " << pose.y_m << ") m overlaps obstacle '" << o.name
        << "'";
      throw InputError(s.str());
    }
  }
}

namespace {
/// Lane r of readings `p`, and the lanes of N rollouts' readings.
template <int N>
ProximityReadings lane_readings(const std::array<Lanes<N>, kIrSensorCount>& p, int r) {
  ProximityReadings out;
  for (int i = 0; i < kIrSensorCount; ++i) out[i] = static_cast<int>(p[i][r]);
  return out;
}
template <int N>
std::array<Lanes<N>, kIrSensorCount> reading_lanes(const std::array<ProximityReadings, N>& p) {
  std::array<Lanes<N>, kIrSensorCount> out;
  for (int i = 0; i < kIrSensorCount; ++i) out[i] = lanes_of<N>([&](int r) { return p[r][i]; });
  return out;
}
}  // namespace

template <int N, bool kShells>
void KinematicSimulator::read_lookup_sensors(const PlanarLanes<N>& poses, RngLanes<N>& rng,
                                             SensorLanes<N>& out, const SensorLanes<N>* gains,
                                             const ShellLanes<N>* shells) const {
  constexpr int kSensors = kIrSensorCount;
  using L = Lanes<N>;
  const L &px = poses.x_m, &py = poses.y_m, &hc = poses.c, &hs = poses.s;
  const L rho2 = px * px + py * py;
  // The robot's position in its own frame: (a, b) = R(-theta) (x, y).
  const L a = hc * px + hs * py;
  const L b = hc * py - hs * px;
  // One 64-bit draw gives the noise of two sensors (U(-1, 1) with 32 bits each), drawn whether
  // or not the noise is on, so that the streams do not depend on it.
  static_assert(kSensors % 2 == 0, "sensor noise is drawn in pairs");
  SensorLanes<N> noise;
  for (int i = 0; i < kSensors; i += 2) rng.symmetric_pair(noise[i], noise[i + 1]);
  if (!scene_->fidelity.reading_noise) noise.fill(L(0.0));
  SensorLanes<N> reading, amplitude;
  for (int i = 0; i < kSensors; ++i) {
    reading[i] = L(reach_.far_reading[i]);
    amplitude[i] = L(reach_.far_noise[i]);
  }
  const L two(2.0), zero(0.0), radius2(scene_->arena.radius_m * scene_->arena.radius_m);
  const bool none_in_reach = bits(rho2 < L(reach_.all_beyond_radius2_m2)) == (1 << N) - 1;
  SensorLanes<N> wall_m;  // with shells: each sensor's distance to the wall, +inf beyond reach
  if constexpr (kShells) wall_m.fill(L(INFINITY));
#pragma GCC unroll 8
  for (int i = 0; i < kSensors && !none_in_reach; ++i) {
    // The wall is within a sensor's reach only when the end of its reach, q = x + R w, lies on
    // or outside the wall circle (which is convex): |q|^2 - R^2 = |x|^2 + 2 (a, b).w + |w|^2 -
    // R^2 >= 0. Beyond its reach a sensor reads the table's last entry.
    const LookupSensor& l = lookup_[i];
    const L beyond = rho2 + two * (a * L(l.end_x_m) + b * L(l.end_y_m)) + L(l.end2_minus_wall2_m2);
    const typename L::Mask reaches = not_less(beyond, zero);
    const int in_reach = bits(reaches);
    if (in_reach == 0) continue;
    // The sensor at p = x + R m looking along u = R e, in arena coordinates:
    //   p.u = (a, b).e + m.e,   |p|^2 = |x|^2 + 2 (a, b).m + |m|^2,
    // and the ray meets the wall circle at t = -p.u + sqrt((p.u)^2 - (|p|^2 - R^2)).
    const L pu = a * L(l.cos_h) + b * L(l.sin_h) + L(l.m_dot_e_m);
    const L cw = rho2 + two * (a * L(l.x_m) + b * L(l.y_m)) + L(l.m2_m2) - radius2;
    // d = 0 when the sensor touches the wall (c >= 0). The cancellation in root - pu costs
    // about 1e-16 |p.u| <= 1e-16 m, nothing beside the table's millimetres, and spares a
    // division on this chain of dependent operations.
    const L d = root_minus_where_negative(cw, pu * pu - cw, pu);
    if constexpr (kShells) wall_m[i] = select(reaches, d, L(INFINITY));
    if (l.even.segments != nullptr) {
      L mean, half_width;
      sample_lanes(l.even, d, mean, half_width);
      reading[i] = select(reaches, mean, reading[i]);
      amplitude[i] = select(reaches, half_width, amplitude[i]);
    } else {
      double mean[N], half_width[N];
      for (int r = 0; r < N; ++r) {
        mean[r] = reading[i][r];
        half_width[r] = amplitude[i][r];
        if (in_reach & (1 << r)) l.table->sample(d[r], mean[r], half_width[r]);
      }
      reading[i] = L::of(mean);
      amplitude[i] = L::of(half_width);
    }
  }
  if constexpr (kShells) see_shells(poses, *shells, wall_m, reading, amplitude);
  // out = round(clamp(reading + amplitude noise, 0, 4095)), rounded half away from zero (the
  // value is >= 0), as truncate(value + 1/2).
  const L top(static_cast<double>(kIrMaxReading)), half(0.5);
  for (int i = 0; i < kSensors; ++i) {
    L mean = reading[i];
    if (gains != nullptr) {
      const L far(reach_.far_reading[i]);
      mean = far + (*gains)[i] * (mean - far);
    }
    const L value = mean + amplitude[i] * noise[i];
    out[i] = truncate(minimum(maximum(value, zero), top) + half);
  }
}

template <int N>
void KinematicSimulator::see_shells(const PlanarLanes<N>& poses, const ShellLanes<N>& shells,
                                    const SensorLanes<N>& wall_m, SensorLanes<N>& reading,
                                    SensorLanes<N>& amplitude) const {
  using L = Lanes<N>;
  const L zero(0.0), inf(INFINITY), radius2(kEpuckShellRadiusM * kEpuckShellRadiusM),
      rho(shell_reflectance_);
  const L &hc = poses.c, &hs = poses.s;
  for (int i = 0; i < kIrSensorCount; ++i) {
    const LookupSensor& l = lookup_[i];
    // The sensor at p = x + R m looking along u = R e, in arena coordinates.
    const L px = poses.x_m + (hc * L(l.x_m) - hs * L(l.y_m));
    const L py = poses.y_m + (hs * L(l.x_m) + hc * L(l.y_m));
    const L ux = hc * L(l.cos_h) - hs * L(l.sin_h);
    const L uy = hs * L(l.cos_h) + hc * L(l.sin_h);
    // sensor/ray_circle.hpp in every lane: t = along - sqrt(r^2 - across^2) where the root is
    // real and t >= 0 (the negated root minus along, exactly), +inf where the ray misses.
    L nearest = inf;
    for (int c = 0; c < shells.count; ++c) {
      const L dx = shells.centres[c].x_m - px, dy = shells.centres[c].y_m - py;
      const L along = ux * dx + uy * dy, across = ux * dy - uy * dx;
      const L inside = radius2 - across * across;
      L t = zero - root_minus_where_negative(zero - inside, inside, along);
      t = select(inside > zero, t, inf);
      t = select(t >= zero, t, inf);
      nearest = minimum(t, nearest);
    }
    const typename L::Mask nearer = nearest < minimum(wall_m[i], L(lookup_reach_m_[i]));
    const int in_view = bits(nearer);
    if (in_view == 0) continue;
    L mean, half_width;
    if (l.even.segments != nullptr) {
      sample_lanes(l.even, nearest, mean, half_width);
    } else {
      double m[N], h[N];
      for (int r = 0; r < N; ++r) {
        m[r] = h[r] = 0.0;
        if (in_view & (1 << r)) l.table->sample(nearest[r], m[r], h[r]);
      }
      mean = L::of(m);
      half_width = L::of(h);
    }
    shell_lookup_reading(rho, L(reach_.far_reading[i]), L(reach_.far_noise[i]), mean, half_width);
    reading[i] = select(nearer, mean, reading[i]);
    amplitude[i] = select(nearer, half_width, amplitude[i]);
  }
}

void KinematicSimulator::read_sensors(const Pose2& pose, Rng& rng, ProximityReadings& out,
                                      const std::vector<Pose2>& others) const {
  if (!others.empty()) require_shell_reflectance();
  const std::size_t n = others.size();
  std::vector<double> x(n), y(n);
  std::vector<ShellCentre<1>> centres(n);
  for (std::size_t c = 0; c < n; ++c)
    centres[c] = {Lanes<1>(others[c].x_m), Lanes<1>(others[c].y_m)};
  const ShellLanes<1> shells{centres.data(), static_cast<int>(n), x.data(), y.data()};
  if (rays_) {
    read_ray_sensors<1>(pose, 0, &shells, rng, out, nullptr);
    return;
  }
  RngLanes<1> lane_rng({rng});
  SensorLanes<1> readings;
  if (n == 0)
    read_lookup_sensors<1>(PlanarLanes<1>(pose), lane_rng, readings, nullptr);
  else
    read_lookup_sensors<1, true>(PlanarLanes<1>(pose), lane_rng, readings, nullptr, &shells);
  rng = lane_rng.lane(0);
  out = lane_readings(readings, 0);
}

template <int N>
void KinematicSimulator::read_ray_sensors(const Pose2& pose, int r, const ShellLanes<N>* shells,
                                          Rng& rng, ProximityReadings& out,
                                          const std::array<double, kIrSensorCount>* gains) const {
  const RigidTransform X_WB = RigidTransform::planar(pose);
  int n = 0;
  if (shells != nullptr) {
    // Only the shells within the sensors' reach in this lane.
    const double see2 = rays_see_m_ * rays_see_m_;
    for (int c = 0; c < shells->count; ++c) {
      const double x = shells->centres[c].x_m[r], y = shells->centres[c].y_m[r];
      const double dx = x - pose.x_m, dy = y - pose.y_m;
      if (!(dx * dx + dy * dy < see2)) continue;
      shells->lane_x_m[n] = x;
      shells->lane_y_m[n] = y;
      ++n;
    }
  }
  if (n == 0) {
    rays_->read(X_WB, rng, out, gains);
    return;
  }
  const ShellCircles circles{shells->lane_x_m, shells->lane_y_m, n, scene_->robot.body_height_m,
                             shell_reflectance_};
  rays_->read(X_WB, rng, out, gains, &circles);
}

template <int N>
inline void KinematicSimulator::keep_inside(PlanarLanes<N>& poses) const {
  using L = Lanes<N>;
  const L rho2 = poses.x_m * poses.x_m + poses.y_m * poses.y_m;
  const int outside = bits(rho2 > L(free_radius_m_ * free_radius_m_));
  if (outside == 0 && obstacles_.empty()) return;
  double x[N], y[N];
  for (int r = 0; r < N; ++r) {
    Pose2 pose = poses.pose(r);
    if ((outside & (1 << r)) || !obstacles_.empty()) keep_inside_slow(pose);
    x[r] = pose.x_m;
    y[r] = pose.y_m;
  }
  poses.x_m = L::of(x);
  poses.y_m = L::of(y);
}

void KinematicSimulator::keep_inside_slow(Pose2& pose) const {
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
       pass < 3 && push_out_of_obstacles(obstacles_, scene_->robot.body_radius_m, pose); ++pass)
    wall();
}

namespace {
template <std::size_t... R>
std::array<Rng, sizeof...(R)> lane_rngs(std::uint64_t seed, std::uint64_t first_stream,
                                        std::index_sequence<R...>) {
  return {Rng(seed, first_stream + R)...};
}

template <int N>
std::array<RolloutDraw, N> lane_draws(const StartPose& start, const ProcessNoise& noise,
                                      std::uint64_t seed, std::uint64_t first_stream) {
  std::array<RolloutDraw, N> d;
  for (int r = 0; r < N; ++r) d[r] = draw_rollout(start, noise, seed, first_stream + r);
  return d;
}
template <int N>
PlanarLanes<N> lane_starts(const std::array<RolloutDraw, N>& draws) {
  Pose2 starts[N];
  for (int r = 0; r < N; ++r) starts[r] = draws[r].start;
  return PlanarLanes<N>(starts);
}
/// Each lane's drawn sensor gains.
template <int N>
std::array<Lanes<N>, kIrSensorCount> lane_ir_gains(const std::array<RolloutDraw, N>& draws) {
  std::array<Lanes<N>, kIrSensorCount> out;
  for (int i = 0; i < kIrSensorCount; ++i)
    out[i] = lanes_of<N>([&](int r) { return draws[r].ir_gain[i]; });
  return out;
}
}  // namespace

// Aligned for AVX (see ShellCentre): a swarm keeps its robots' lanes on the heap.
template <int N>
struct alignas(32) KinematicSimulator::Rollouts {
  /// Lane r is stream first_stream + r of `seed`, starting where it draws from `start`, with
  /// the faults of `schedule`.
  Rollouts(const KinematicSimulator& sim, const StartPose& start, std::uint64_t seed,
           std::uint64_t first_stream, const FaultSchedule& schedule)
      : rng(lane_rngs(seed, first_stream, std::make_index_sequence<N>())),
        motor(sim.motor_),
        draw(lane_draws<N>(start, sim.noise_, seed, first_stream)),
        ir_gain(lane_ir_gains<N>(draw)),
        pose(lane_starts<N>(draw)),
        fault_rng(
            lane_rngs(seed, first_stream + kFaultStreamOffset, std::make_index_sequence<N>())),
        faults(schedule, start.t0_s),
        healthy(schedule.healthy()),
        moving(start.moving) {
    set_wheel_gains();
    for (int r = 0; r < N; ++r) {
      drift[r] = WheelGainDrift(draw[r], sim.noise_, seed, first_stream + r);
      // Each rollout its own controller run (the paper's controller, called inline, has none).
      if (sim.braitenberg_ == nullptr) controller[r] = sim.scene_->controller->start();
    }
    // A start drawn near the wall may lie a little beyond the free circle.
    if (start.position_sd_m > 0.0) sim.keep_inside(pose);
  }

  /// The motors take each lane's wheel gains as drawn (or as drifted since).
  void set_wheel_gains() {
    motor.set_gains(lanes_of<N>([&](int r) { return draw[r].left_gain; }),
                    lanes_of<N>([&](int r) { return draw[r].right_gain; }));
  }

  RngLanes<N> rng;
  MotorLanes<N> motor;
  std::array<RolloutDraw, N> draw;
  SensorLanes<N> ir_gain;  // each lane's drawn sensor gains
  std::array<WheelGainDrift, N> drift{};
  PlanarLanes<N> pose;
  SensorLanes<N> ir{};      // the latest readings (whole counts)
  SensorLanes<N> before{};  // a faulty refresh's readings before the faults act
  std::array<std::unique_ptr<ControllerRun>, N> controller;
  std::array<Rng, N> fault_rng;    // the fault stream of each lane (IR noise faults)
  FaultTimeline faults;            // every lane starts at the same run time
  bool healthy;                    // no fault at all
  std::int64_t last_refresh = -1;  // every lane is refreshed at the same steps
  bool moving;                     // the wheels start at their first targets
};

template <int N>
inline void KinematicSimulator::sense(Rollouts<N>& lanes, std::int64_t k,
                                      const ShellLanes<N>* shells) const {
  const std::int64_t refresh =
      every_step_ ? k : sensor_refresh_index(k, scene_->fidelity.sensor_refresh_hz);
  if (refresh == lanes.last_refresh) return;
  const FaultEffect* effect = lanes.healthy ? nullptr : &lanes.faults.at(k);
  const bool faulty_readings = effect != nullptr && effect->changes_readings;
  if (faulty_readings) lanes.before = lanes.ir;
  if (rays_) {
    std::array<ProximityReadings, N> readings;
    for (int r = 0; r < N; ++r) {
      Rng rng = lanes.rng.lane(r);
      read_ray_sensors(lanes.pose.pose(r), r, shells, rng, readings[r],
                       ir_gains_ ? &lanes.draw[r].ir_gain : nullptr);
      lanes.rng.set_lane(r, rng);
    }
    lanes.ir = reading_lanes<N>(readings);
  } else if (shells != nullptr && shells->count > 0) {
    read_lookup_sensors<N, true>(lanes.pose, lanes.rng, lanes.ir,
                                 ir_gains_ ? &lanes.ir_gain : nullptr, shells);
  } else {
    read_lookup_sensors<N>(lanes.pose, lanes.rng, lanes.ir, ir_gains_ ? &lanes.ir_gain : nullptr);
  }
  if (faulty_readings) {
    std::array<ProximityReadings, N> readings;
    for (int r = 0; r < N; ++r) {
      readings[r] = lane_readings(lanes.ir, r);
      effect->apply_to_readings(readings[r], lane_readings(lanes.before, r),
                                lanes.last_refresh >= 0, lanes.fault_rng[r]);
    }
    lanes.ir = reading_lanes<N>(readings);
  }
  lanes.last_refresh = refresh;
}

template <int N>
inline void KinematicSimulator::act(Rollouts<N>& lanes, std::int64_t k,
                                    WheelCommand* commands) const {
  command(lanes, k, commands);
  for (int j = 0; j < steps_per_control_; ++j) move(lanes);
}

template <int N>
inline void KinematicSimulator::command(Rollouts<N>& lanes, std::int64_t k,
                                        WheelCommand* commands) const {
  using L = Lanes<N>;
  if (gains_drift_) {
    bool changed = false;
    for (int r = 0; r < N; ++r)
      changed |= lanes.drift[r].advance(k, lanes.draw[r].left_gain, lanes.draw[r].right_gain);
    if (changed) lanes.set_wheel_gains();
  }
  const FaultEffect* effect = lanes.healthy ? nullptr : &lanes.faults.at(k);
  // The paper's controller in every lane at once, any other through each rollout's run; a
  // lane's WheelCommand only where one is needed (another controller, a fault, the trace).
  L left, right;
  const bool in_lanes = braitenberg_ != nullptr;
  if (in_lanes) obstacle_avoidance_commands(lanes.ir, left, right);
  if (!in_lanes || effect != nullptr || commands != nullptr) {
    WheelCommand lane_commands[N];
    for (int r = 0; r < N; ++r) {
      WheelCommand& c = lane_commands[r];
      c = in_lanes
              ? WheelCommand{static_cast<int>(left[r]), static_cast<int>(right[r])}
              : lanes.controller[r]->step(lane_readings(lanes.ir, r), double(k) * kControlPeriodS);
      if (effect != nullptr) c = effect->command(c);
      if (commands != nullptr) commands[r] = c;
    }
    left = lanes_of<N>([&](int r) { return lane_commands[r].left_steps_s; });
    right = lanes_of<N>([&](int r) { return lane_commands[r].right_steps_s; });
  }
  // One 64-bit draw a lane for both wheels' noise (MotorResponse::set_command).
  L u_left, u_right;
  lanes.rng.symmetric_pair(u_left, u_right);
  lanes.motor.set_targets(left, right, u_left, u_right);
  if (effect != nullptr && effect->stops_a_wheel)
    lanes.motor.stop(effect->wheel_stuck[kLeftWheel], effect->wheel_stuck[kRightWheel]);
  if (k == 0 && lanes.moving) lanes.motor.settle();
}

template <int N>
inline void KinematicSimulator::move(Rollouts<N>& lanes) const {
  using L = Lanes<N>;
  lanes.motor.advance();
  L v, w;
  velocity_.apply(lanes.motor.left_rad_s(), lanes.motor.right_rad_s(), v, w);
  advance_arcs(lanes.pose, v, w, scene_->fidelity.dt_s);
  keep_inside(lanes.pose);
}

#if FORESIGHT_HAS_AVX2_LANES
// Compiled for AVX2 with everything it calls inlined into it (flatten), so that the lanes'
// operations are AVX instructions; the functions it inlines keep their default-target copies
// for the other paths. A step is a long chain of dependent operations (the pose, the readings,
// the commands, the wheels, the pose again) on which a core mostly waits with one register of
// four lanes; Lanes<8> puts two registers' instructions side by side, so each runs while the
// other waits: faster than two Rollouts<4> stepped in turn or one alone (the measurements:
// bench/results/README.md, "Measured choices in the code").
__attribute__((target("avx2"), flatten)) void KinematicSimulator::rollouts8(
    const StartPose& start, std::int64_t control_steps, std::uint64_t seed,
    std::uint64_t first_stream, Pose2* out) const {
  Rollouts<8> lanes(*this, start, seed, first_stream, faults_);
  for (std::int64_t k = 0; k < control_steps; ++k) {
    sense(lanes, k);
    act(lanes, k, nullptr);
  }
  for (int r = 0; r < 8; ++r) out[r] = lanes.pose.pose(r);
}
#endif

Pose2 KinematicSimulator::rollout(const StartPose& start, std::int64_t control_steps,
                                  std::uint64_t seed, std::uint64_t stream,
                                  std::vector<TraceRow>* trace) const {
  Rollouts<1> lane(*this, start, seed, stream, faults_);
  WheelCommand command[1];
  for (std::int64_t k = 0; k < control_steps; ++k) {
    sense(lane, k);
    act(lane, k, trace != nullptr ? command : nullptr);
    if (trace != nullptr)
      trace->push_back({k + 1, lane.pose.pose(0), lane_readings(lane.ir, 0), command[0]});
  }
  return lane.pose.pose(0);
}

void KinematicSimulator::rollouts(const StartPose& start, std::int64_t control_steps,
                                  std::uint64_t seed, std::uint64_t first_stream, int count,
                                  Pose2* out) const {
  // Eight rollouts at a time as eight AVX2 lanes (two registers) where the CPU has them, then two
  // at a time as two SSE2 lanes, an odd one alone: a pair sharing SSE2 instructions is faster
  // than two rollouts whose scalar operations are interleaved, and those than one at a time
  // (bench/results/README.md, "Measured choices in the code").
  int first = 0;
#if FORESIGHT_HAS_AVX2_LANES
  if (avx2_) {
    for (; first + 8 <= count; first += 8)
      rollouts8(start, control_steps, seed, first_stream + std::uint64_t(first), out + first);
  }
#endif
  for (; first + 2 <= count; first += 2) {
    Rollouts<2> lanes(*this, start, seed, first_stream + std::uint64_t(first), faults_);
    for (std::int64_t k = 0; k < control_steps; ++k) {
      sense(lanes, k);
      act(lanes, k, nullptr);
    }
    out[first] = lanes.pose.pose(0);
    out[first + 1] = lanes.pose.pose(1);
  }
  if (first < count)
    out[first] = rollout(start, control_steps, seed, first_stream + std::uint64_t(first), nullptr);
}

// ---- Swarms (the file note of kinematic_simulator.hpp) ----

namespace {
bool single_robot(const SwarmStart& start) {
  return start.robots.size() == 1 && start.replayed.empty();
}

/// A replayed robot's pose at the start of control step k (its first before it, held past its
/// path's end).
const Pose2& pose_of_replayed(const ReplayedRobot& robot, std::int64_t k) {
  const std::size_t last = robot.poses.size() - 1;
  if (k <= 0) return robot.poses.front();
  return robot.poses[k < std::int64_t(last) ? std::size_t(k) : last];
}

/// Lane r of `l` set to `value`, the other lanes unchanged.
template <int N>
void set_one_lane(Lanes<N>& l, int r, double value) {
  double v[N];
  for (int q = 0; q < N; ++q) v[q] = l[q];
  v[r] = value;
  l = Lanes<N>::of(v);
}
}  // namespace

template <int N>
struct KinematicSimulator::Swarm {
  /// Robot j's lanes are streams first_stream + j * kRobotStreamStride + r of `seed`.
  Swarm(const KinematicSimulator& sim, const SwarmStart& start, std::uint64_t seed,
        std::uint64_t first_stream)
      : replayed(start.replayed) {
    for (std::size_t j = 0; j < start.robots.size(); ++j)
      robots.push_back(std::make_unique<Rollouts<N>>(
          sim, start.robots[j], seed, first_stream + std::uint64_t(j) * kRobotStreamStride,
          sim.faults_of(j)));
    const std::size_t bodies = robots.size() + replayed.size();
    shells.resize(bodies);
    lane_x.resize(bodies);
    lane_y.resize(bodies);
    fixed_x_m.resize(replayed.size());
    fixed_y_m.resize(replayed.size());
    for (std::vector<double>* v :
         {&contact.x, &contact.y, &contact.theta, &contact.push_x, &contact.push_y})
      v->resize(robots.size());
    contact.pushed.resize(robots.size());
  }
  /// Whether there are bodies to meet: more than one robot, replayed ones counted.
  bool several() const { return robots.size() + replayed.size() > 1; }
  /// The replayed robots' centres at the end of sub-step `sub` (1 .. `subs`) of control step k:
  /// from pose k to pose k + 1 of their paths, linearly.
  void place_replayed(std::int64_t k, int sub, int subs) {
    for (std::size_t q = 0; q < replayed.size(); ++q) {
      const Pose2& a = pose_of_replayed(replayed[q], k);
      const Pose2& b = pose_of_replayed(replayed[q], k + 1);
      if (sub == subs) {
        fixed_x_m[q] = b.x_m, fixed_y_m[q] = b.y_m;
      } else {
        const double f = double(sub) / double(subs);
        fixed_x_m[q] = a.x_m + (b.x_m - a.x_m) * f;
        fixed_y_m[q] = a.y_m + (b.y_m - a.y_m) * f;
      }
    }
  }

  std::vector<std::unique_ptr<Rollouts<N>>> robots;
  const std::vector<ReplayedRobot>& replayed;
  std::vector<ShellCentre<N>> shells;        // the shells in view of one robot
  std::vector<double> lane_x, lane_y;        // those of one lane (the ray model)
  std::vector<double> fixed_x_m, fixed_y_m;  // the replayed robots' centres now
  ContactLane contact;                       // one lane's contacts
};

const FaultSchedule& KinematicSimulator::faults_of(std::size_t j) const {
  if (j == 0) return faults_;
  for (const auto& named : named_faults_)
    if (std::size_t(named.first) == j) return named.second;
  return every_robot_faults_;
}

void KinematicSimulator::require_shell_reflectance() const {
  if (!has_shell_reflectance_) shell_reflectance(scene_->calibration, scene_->fidelity.sensor);
}

void KinematicSimulator::check_swarm_start(const SwarmStart& start) const {
  require_swarm_layout(*this, start, scene_->robot.body_radius_m);
  if (!single_robot(start)) require_shell_reflectance();
}

template <int N>
KinematicSimulator::ShellLanes<N> KinematicSimulator::shells_in_reach(Swarm<N>& swarm,
                                                                      std::size_t j,
                                                                      std::int64_t k) const {
  using L = Lanes<N>;
  const double see_m = rays_ ? rays_see_m_ : lookup_sees_m_;
  const L see2(see_m * see_m);
  const PlanarLanes<N>& me = swarm.robots[j]->pose;
  int n = 0;
  // A distance test a body: one that no lane's sensors can reach is left out.
  const auto consider = [&](const L& x, const L& y) {
    const L dx = x - me.x_m, dy = y - me.y_m;
    if (bits(dx * dx + dy * dy < see2) == 0) return;
    swarm.shells[std::size_t(n)] = {x, y};
    ++n;
  };
  for (std::size_t i = 0; i < swarm.robots.size(); ++i)
    if (i != j) consider(swarm.robots[i]->pose.x_m, swarm.robots[i]->pose.y_m);
  for (const ReplayedRobot& q : swarm.replayed) {
    const Pose2& p = pose_of_replayed(q, k);
    consider(L(p.x_m), L(p.y_m));
  }
  return {swarm.shells.data(), n, swarm.lane_x.data(), swarm.lane_y.data()};
}

void KinematicSimulator::resolve_lane_contacts(ContactLane& lane,
                                               const std::vector<double>& fixed_x_m,
                                               const std::vector<double>& fixed_y_m) const {
  const double apart_m = 2.0 * scene_->robot.body_radius_m, apart2 = apart_m * apart_m;
  const std::size_t robots = lane.x.size();
  for (int pass = 0; pass < kContactPasses; ++pass) {
    bool any = false;
    for (std::size_t i = 0; i < robots; ++i) {
      // Robot i's pushes from the positions before the pass, summed in the others' order.
      double px = 0.0, py = 0.0;
      bool pushed = false;
      const auto push = [&](double ox, double oy, double share, int side) {
        const double dx = lane.x[i] - ox, dy = lane.y[i] - oy;
        const double d2 = dx * dx + dy * dy;
        if (!(d2 < apart2)) return;
        const double d = std::sqrt(d2), amount = share * (apart_m - d);
        // Centres that coincide part along x, the lower index towards -x.
        px += d > 0.0 ? dx / d * amount : double(side) * amount;
        py += d > 0.0 ? dy / d * amount : 0.0;
        pushed = true;
      };
      for (std::size_t o = 0; o < robots; ++o)
        if (o != i) push(lane.x[o], lane.y[o], 0.5, o < i ? 1 : -1);
      for (std::size_t q = 0; q < fixed_x_m.size(); ++q) push(fixed_x_m[q], fixed_y_m[q], 1.0, 1);
      lane.push_x[i] = px;
      lane.push_y[i] = py;
      lane.pushed[i] = pushed;
      any |= pushed;
    }
    if (!any) return;
    for (std::size_t i = 0; i < robots; ++i) {
      if (!lane.pushed[i]) continue;
      Pose2 pose{lane.x[i] + lane.push_x[i], lane.y[i] + lane.push_y[i], lane.theta[i]};
      keep_inside_slow(pose);
      lane.x[i] = pose.x_m;
      lane.y[i] = pose.y_m;
    }
  }
}

template <int N>
void KinematicSimulator::resolve_contacts(Swarm<N>& swarm) const {
  using L = Lanes<N>;
  const L apart2(4.0 * scene_->robot.body_radius_m * scene_->robot.body_radius_m);
  const std::size_t robots = swarm.robots.size();
  // The lanes in which two bodies overlap (the same test as resolve_lane_contacts').
  int touching = 0;
  for (std::size_t i = 0; i < robots; ++i) {
    const PlanarLanes<N>& a = swarm.robots[i]->pose;
    for (std::size_t o = i + 1; o < robots; ++o) {
      const PlanarLanes<N>& b = swarm.robots[o]->pose;
      const L dx = a.x_m - b.x_m, dy = a.y_m - b.y_m;
      touching |= bits(dx * dx + dy * dy < apart2);
    }
    for (std::size_t q = 0; q < swarm.fixed_x_m.size(); ++q) {
      const L dx = a.x_m - L(swarm.fixed_x_m[q]), dy = a.y_m - L(swarm.fixed_y_m[q]);
      touching |= bits(dx * dx + dy * dy < apart2);
    }
  }
  for (int r = 0; touching != 0 && r < N; ++r) {
    if (!(touching & (1 << r))) continue;
    ContactLane& lane = swarm.contact;
    for (std::size_t i = 0; i < robots; ++i) {
      const PlanarLanes<N>& p = swarm.robots[i]->pose;
      lane.x[i] = p.x_m[r], lane.y[i] = p.y_m[r], lane.theta[i] = p.theta_rad[r];
    }
    resolve_lane_contacts(lane, swarm.fixed_x_m, swarm.fixed_y_m);
    for (std::size_t i = 0; i < robots; ++i) {
      PlanarLanes<N>& p = swarm.robots[i]->pose;
      set_one_lane(p.x_m, r, lane.x[i]);
      set_one_lane(p.y_m, r, lane.y[i]);
    }
  }
}

template <int N>
inline void KinematicSimulator::swarm_step(Swarm<N>& swarm, std::int64_t k,
                                           WheelCommand* commands) const {
  const std::size_t robots = swarm.robots.size();
  for (std::size_t j = 0; j < robots; ++j) {
    const ShellLanes<N> shells = shells_in_reach(swarm, j, k);
    sense(*swarm.robots[j], k, &shells);
  }
  for (std::size_t j = 0; j < robots; ++j)
    command(*swarm.robots[j], k, commands != nullptr ? commands + j * N : nullptr);
  for (int sub = 1; sub <= steps_per_control_; ++sub) {
    for (std::size_t j = 0; j < robots; ++j) move(*swarm.robots[j]);
    if (!swarm.several()) continue;
    swarm.place_replayed(k, sub, steps_per_control_);
    resolve_contacts(swarm);
  }
}

template <int N>
void KinematicSimulator::run_swarm(const SwarmStart& start, std::int64_t control_steps,
                                   std::uint64_t seed, std::uint64_t first_stream, Pose2* out,
                                   std::vector<std::vector<TraceRow>>* traces) const {
  Swarm<N> swarm(*this, start, seed, first_stream);
  const std::size_t robots = swarm.robots.size();
  if (swarm.several()) {  // drawn starts may overlap
    swarm.place_replayed(-1, 1, 1);
    resolve_contacts(swarm);
  }
  std::vector<WheelCommand> commands(traces != nullptr ? robots * N : 0);
  for (std::int64_t k = 0; k < control_steps; ++k) {
    swarm_step(swarm, k, traces != nullptr ? commands.data() : nullptr);
    if (traces == nullptr) continue;
    for (std::size_t j = 0; j < robots; ++j) {
      const Rollouts<N>& lane = *swarm.robots[j];
      (*traces)[j].push_back(
          {k + 1, lane.pose.pose(0), lane_readings(lane.ir, 0), commands[j * N]});
    }
  }
  for (int r = 0; r < N; ++r)
    for (std::size_t j = 0; j < robots; ++j)
      out[std::size_t(r) * robots + j] = swarm.robots[j]->pose.pose(r);
}

#if FORESIGHT_HAS_AVX2_LANES
// As rollouts8: everything inlined, compiled for AVX2.
__attribute__((target("avx2"), flatten)) void KinematicSimulator::swarm_rollouts8(
    const SwarmStart& start, std::int64_t control_steps, std::uint64_t seed,
    std::uint64_t first_stream, Pose2* out) const {
  run_swarm<8>(start, control_steps, seed, first_stream, out, nullptr);
}
#endif

void KinematicSimulator::swarm_rollout(const SwarmStart& start, std::int64_t control_steps,
                                       std::uint64_t seed, std::uint64_t stream, Pose2* out,
                                       std::vector<std::vector<TraceRow>>* traces) const {
  if (start.robots.empty()) throw InputError("a swarm needs at least one robot");
  if (!single_robot(start)) require_shell_reflectance();
  if (traces != nullptr) traces->assign(start.robots.size(), {});
  run_swarm<1>(start, control_steps, seed, stream, out, traces);
}

void KinematicSimulator::swarm_rollouts(const SwarmStart& start, std::int64_t control_steps,
                                        std::uint64_t seed, std::uint64_t first_stream, int count,
                                        Pose2* out) const {
  if (start.robots.empty()) throw InputError("a swarm needs at least one robot");
  if (!single_robot(start)) require_shell_reflectance();
  const std::size_t robots = start.robots.size();
  // As rollouts(): eight at a time in AVX2 lanes, then pairs, then one alone.
  int first = 0;
#if FORESIGHT_HAS_AVX2_LANES
  if (avx2_) {
    for (; first + 8 <= count; first += 8)
      swarm_rollouts8(start, control_steps, seed, first_stream + std::uint64_t(first),
                      out + std::size_t(first) * robots);
  }
#endif
  for (; first + 2 <= count; first += 2)
    run_swarm<2>(start, control_steps, seed, first_stream + std::uint64_t(first),
                 out + std::size_t(first) * robots, nullptr);
  if (first < count)
    run_swarm<1>(start, control_steps, seed, first_stream + std::uint64_t(first),
                 out + std::size_t(first) * robots, nullptr);
}

}  // namespace foresight
