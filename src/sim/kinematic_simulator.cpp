#include "sim/kinematic_simulator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <utility>

#include "control/braitenberg_lanes.hpp"
#include "foresight/core/error.hpp"
#include "foresight/core/rng.hpp"
#include "foresight/rollout/rollout_draw.hpp"
#include "rollout/ir_sensors.hpp"
#include "rollout/planar_scenery.hpp"
#include "sensor/ir_lookup_lanes.hpp"

namespace foresight {

KinematicSimulator::KinematicSimulator(std::shared_ptr<const Scene> shared_scene)
    : scene_(std::move(shared_scene)),
      wheels_(effective_wheels(scene_->robot, scene_->calibration)),
      velocity_(wheels_),
      motor_(scene_->calibration.motor, scene_->fidelity.wheel_noise, scene_->fidelity.dt_s),
      braitenberg_(dynamic_cast<const ObstacleAvoidanceController*>(scene_->controller.get())),
      faults_(scene_->faults),
      healthy_(faults_.healthy()),
      every_step_(!(scene_->fidelity.sensor_refresh_hz > 0.0)),
      noise_(scene_->calibration.spread.process_for(scene_->fidelity.preset)),
      ir_gains_(noise_.ir_gain_sd > 0.0),
      gains_drift_(noise_.wheel_gain_time_s > 0.0 && noise_.wheel_gain_sd > 0.0) {
  const Scene& scene = *scene_;
  const Fidelity& f = scene.fidelity;
  require_dynamics(f, Dynamics::kinematic);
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

template <int N>
void KinematicSimulator::read_lookup_sensors(const PlanarLanes<N>& poses, RngLanes<N>& rng,
                                             SensorLanes<N>& out,
                                             const SensorLanes<N>* gains) const {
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

void KinematicSimulator::read_sensors(const Pose2& pose, Rng& rng, ProximityReadings& out) const {
  if (rays_) {
    rays_->read(RigidTransform::planar(pose), rng, out);
    return;
  }
  RngLanes<1> lane_rng({rng});
  SensorLanes<1> readings;
  read_lookup_sensors<1>(PlanarLanes<1>(pose), lane_rng, readings, nullptr);
  rng = lane_rng.lane(0);
  out = lane_readings(readings, 0);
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

template <int N>
struct KinematicSimulator::Rollouts {
  /// Lane r is stream first_stream + r of `seed`, starting where it draws from `start`.
  Rollouts(const KinematicSimulator& sim, const StartPose& start, std::uint64_t seed,
           std::uint64_t first_stream)
      : rng(lane_rngs(seed, first_stream, std::make_index_sequence<N>())),
        motor(sim.motor_),
        draw(lane_draws<N>(start, sim.noise_, seed, first_stream)),
        ir_gain(lane_ir_gains<N>(draw)),
        pose(lane_starts<N>(draw)),
        fault_rng(
            lane_rngs(seed, first_stream + kFaultStreamOffset, std::make_index_sequence<N>())),
        faults(sim.faults_, start.t0_s),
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
  SensorLanes<N> ir{};  // the latest readings (whole counts)
  std::array<std::unique_ptr<ControllerRun>, N> controller;
  std::array<Rng, N> fault_rng;    // the fault stream of each lane (IR noise faults)
  FaultTimeline faults;            // every lane starts at the same run time
  std::int64_t last_refresh = -1;  // every lane is refreshed at the same steps
  bool moving;                     // the wheels start at their first targets
};

template <int N>
inline void KinematicSimulator::sense(Rollouts<N>& lanes, std::int64_t k) const {
  const std::int64_t refresh =
      every_step_ ? k : sensor_refresh_index(k, scene_->fidelity.sensor_refresh_hz);
  if (refresh == lanes.last_refresh) return;
  const FaultEffect* effect = healthy_ ? nullptr : &lanes.faults.at(k);
  const bool faulty_readings = effect != nullptr && effect->changes_readings;
  SensorLanes<N> before;
  if (faulty_readings) before = lanes.ir;
  if (rays_) {
    std::array<ProximityReadings, N> readings;
    for (int r = 0; r < N; ++r) {
      Rng rng = lanes.rng.lane(r);
      rays_->read(RigidTransform::planar(lanes.pose.pose(r)), rng, readings[r],
                  ir_gains_ ? &lanes.draw[r].ir_gain : nullptr);
      lanes.rng.set_lane(r, rng);
    }
    lanes.ir = reading_lanes<N>(readings);
  } else {
    read_lookup_sensors<N>(lanes.pose, lanes.rng, lanes.ir, ir_gains_ ? &lanes.ir_gain : nullptr);
  }
  if (faulty_readings) {
    std::array<ProximityReadings, N> readings;
    for (int r = 0; r < N; ++r) {
      readings[r] = lane_readings(lanes.ir, r);
      effect->apply_to_readings(readings[r], lane_readings(before, r), lanes.last_refresh >= 0,
                                lanes.fault_rng[r]);
    }
    lanes.ir = reading_lanes<N>(readings);
  }
  lanes.last_refresh = refresh;
}

template <int N>
inline void KinematicSimulator::act(Rollouts<N>& lanes, std::int64_t k,
                                    WheelCommand* commands) const {
  using L = Lanes<N>;
  if (gains_drift_) {
    bool changed = false;
    for (int r = 0; r < N; ++r)
      changed |= lanes.drift[r].advance(k, lanes.draw[r].left_gain, lanes.draw[r].right_gain);
    if (changed) lanes.set_wheel_gains();
  }
  const FaultEffect* effect = healthy_ ? nullptr : &lanes.faults.at(k);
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
  const double dt = scene_->fidelity.dt_s;
  for (int j = 0; j < steps_per_control_; ++j) {
    lanes.motor.advance();
    L v, w;
    velocity_.apply(lanes.motor.left_rad_s(), lanes.motor.right_rad_s(), v, w);
    advance_arcs(lanes.pose, v, w, dt);
    keep_inside(lanes.pose);
  }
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
  Rollouts<8> lanes(*this, start, seed, first_stream);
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
  Rollouts<1> lane(*this, start, seed, stream);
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
    Rollouts<2> lanes(*this, start, seed, first_stream + std::uint64_t(first));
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

}  // namespace foresight
