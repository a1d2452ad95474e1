#include "sim/kinematic_simulator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <utility>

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

KinematicSimulator::KinematicSimulator(const Scene& scene)
    : scene_(scene),
      wheels_(effective_wheels(scene.robot, scene.calibration)),
      velocity_(wheels_),
      braitenberg_(dynamic_cast<const ObstacleAvoidanceController*>(scene.controller.get())),
      healthy_(scene.fault.healthy()),
      every_step_(!(scene.fidelity.sensor_refresh_hz > 0.0)) {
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
  free_radius_m_ = scene.arena.radius_m - scene.robot.body_radius_m;
  if (!(free_radius_m_ > 0.0))
    throw InputError::in_file(scene.arena.source, "the arena is smaller than the robot");
  for (int i = 0; i < kIrSensorCount; ++i) {
    const IrMount& m = scene.robot.ir[i];
    LookupSensor& l = lookup_[i];
    l.cos_h = std::cos(m.heading_rad);
    l.sin_h = std::sin(m.heading_rad);
    l.x_m = m.x_m;
    l.y_m = m.y_m;
    l.m_dot_e_m = m.x_m * l.cos_h + m.y_m * l.sin_h;
    l.m2_m2 = m.x_m * m.x_m + m.y_m * m.y_m;
    l.table = &scene.calibration.ir_lookup.sensors[i];
    const double reach_m = l.table->max_distance_m();
    l.table->sample(reach_m, reach_.far_reading[i], reach_.far_noise[i]);
    reach_.end_x_m[i] = m.x_m + reach_m * l.cos_h;
    reach_.end_y_m[i] = m.y_m + reach_m * l.sin_h;
    reach_.end2_minus_wall2_m2[i] = reach_.end_x_m[i] * reach_.end_x_m[i] +
                                    reach_.end_y_m[i] * reach_.end_y_m[i] -
                                    scene.arena.radius_m * scene.arena.radius_m;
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

namespace {
/// Copies of the lanes' generators.
template <class Lane, std::size_t N, std::size_t... R>
std::array<Rng, N> lane_rngs(const Lane (&lanes)[N], std::index_sequence<R...>) {
  return {lanes[R].rng...};
}
}  // namespace

template <int N>
void KinematicSimulator::read_lookup_sensors(const SensorLane (&lanes)[N]) const {
  constexpr int n = kIrSensorCount;
  const double radius2 = scene_.arena.radius_m * scene_.arena.radius_m;
  // Each loop below runs over the lanes innermost, so that their operations interleave.
  double rho2[N], a[N], b[N];
  for (int r = 0; r < N; ++r) {
    const Pose2& pose = lanes[r].pose;
    const HeadingCosSin& h = lanes[r].heading;
    rho2[r] = pose.x_m * pose.x_m + pose.y_m * pose.y_m;
    // The robot's position in its own frame: (a, b) = R(-theta) (x, y).
    a[r] = h.c * pose.x_m + h.s * pose.y_m;
    b[r] = h.c * pose.y_m - h.s * pose.x_m;
  }
  // One 64-bit draw gives the noise of two sensors (U(-1, 1) with 32 bits each), drawn whether
  // or not the noise is on, so that the streams do not depend on it.
  static_assert(n % 2 == 0, "sensor noise is drawn in pairs");
  // The generators are copied in and out so that their states stay in registers across the
  // draws (through a reference they go to memory and back at every draw).
  std::array<double, n> noise[N];
  std::array<Rng, N> rng = lane_rngs(lanes, std::make_index_sequence<N>());
  for (int i = 0; i < n; i += 2)
    for (int r = 0; r < N; ++r) rng[r].symmetric_pair(noise[r][i], noise[r][i + 1]);
  for (int r = 0; r < N; ++r) lanes[r].rng = rng[r];
  if (!scene_.fidelity.reading_noise)
    for (int r = 0; r < N; ++r) noise[r].fill(0.0);
  // The wall is within a sensor's reach only when the end of its reach, q = x + R w, lies on or
  // outside the wall circle (which is convex): |q|^2 - R^2 = |x|^2 + 2 (a, b).w + |w|^2 - R^2
  // >= 0. Beyond its reach a sensor reads the table's last entry.
  std::array<double, n> beyond[N], reading[N], amplitude[N];
  for (int r = 0; r < N; ++r) {
    reading[r] = reach_.far_reading;
    amplitude[r] = reach_.far_noise;
    for (int i = 0; i < n; ++i)
      beyond[r][i] = rho2[r] + 2.0 * (a[r] * reach_.end_x_m[i] + b[r] * reach_.end_y_m[i]) +
                     reach_.end2_minus_wall2_m2[i];
  }
  for (int i = 0; i < n; ++i) {
    const LookupSensor& l = lookup_[i];
    for (int r = 0; r < N; ++r) {
      if (beyond[r][i] < 0.0) continue;
      // The sensor at p = x + R m looking along u = R e, in arena coordinates:
      //   p.u = (a, b).e + m.e,   |p|^2 = |x|^2 + 2 (a, b).m + |m|^2,
      // and the ray meets the wall circle at t = -p.u + sqrt((p.u)^2 - (|p|^2 - R^2)).
      const double pu = a[r] * l.cos_h + b[r] * l.sin_h + l.m_dot_e_m;
      const double c = rho2[r] + 2.0 * (a[r] * l.x_m + b[r] * l.y_m) + l.m2_m2 - radius2;
      // d = 0 when the sensor touches the wall (c >= 0). The cancellation in root - pu costs
      // about 1e-16 |p.u| <= 1e-16 m, nothing beside the table's millimetres, and spares a
      // division on this chain of dependent operations.
      const double d = c < 0.0 ? std::sqrt(pu * pu - c) - pu : 0.0;
      l.table->sample(d, reading[r][i], amplitude[r][i]);
    }
  }
  for (int r = 0; r < N; ++r) {
    for (int i = 0; i < n; ++i) {
      // Clamped to the ADC range, then rounded half away from zero (it is >= 0).
      const double v =
          std::clamp(reading[r][i] + amplitude[r][i] * noise[r][i], 0.0, double(kIrMaxReading));
      lanes[r].out[i] = static_cast<int>(v + 0.5);
    }
  }
}

void KinematicSimulator::read_sensors(const Pose2& pose, Rng& rng, ProximityReadings& out) const {
  if (rays_) {
    rays_->read(RigidTransform::planar(pose), rng, out);
    return;
  }
  const HeadingCosSin h = heading_cos_sin(pose.theta_rad);
  read_lookup_sensors<1>({SensorLane{pose, h, rng, out}});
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
       pass < 3 && push_out_of_obstacles(obstacles_, scene_.robot.body_radius_m, pose); ++pass)
    wall();
}

/// Everything one rollout changes as it runs.
struct KinematicSimulator::RolloutState {
  RolloutState(const KinematicSimulator& sim, const Pose2& start, std::uint64_t seed,
               std::uint64_t stream)
      : rng(seed, stream),
        motor(sim.scene_.calibration.motor, sim.scene_.fidelity.wheel_noise,
              sim.scene_.fidelity.dt_s),
        pose(start),
        heading(heading_cos_sin(start.theta_rad)) {}

  Rng rng;
  MotorResponse motor;
  Pose2 pose;
  HeadingCosSin heading;
  ProximityReadings ir{};
  std::int64_t last_refresh = -1;
};

template <int N>
inline void KinematicSimulator::sense(RolloutState* const (&lanes)[N], std::int64_t k) const {
  // Every lane is at step k and refreshed at the same steps before, so one test serves all.
  const std::int64_t refresh =
      every_step_ ? k : sensor_refresh_index(k, scene_.fidelity.sensor_refresh_hz);
  if (refresh == lanes[0]->last_refresh) return;
  if (rays_) {
    for (RolloutState* r : lanes) read_sensors(r->pose, r->rng, r->ir);
  } else if constexpr (N == 1) {
    read_lookup_sensors<1>({{lanes[0]->pose, lanes[0]->heading, lanes[0]->rng, lanes[0]->ir}});
  } else {
    static_assert(N == 2, "lanes come one or two at a time");
    read_lookup_sensors<2>({{lanes[0]->pose, lanes[0]->heading, lanes[0]->rng, lanes[0]->ir},
                            {lanes[1]->pose, lanes[1]->heading, lanes[1]->rng, lanes[1]->ir}});
  }
  for (RolloutState* r : lanes) r->last_refresh = refresh;
}

template <int N>
inline void KinematicSimulator::act(RolloutState* const (&lanes)[N],
                                    WheelCommand (&commands)[N]) const {
  for (int r = 0; r < N; ++r) {
    // The paper's controller called directly (inlined), any other through its interface.
    const WheelCommand law = braitenberg_
                                 ? braitenberg_->ObstacleAvoidanceController::step(lanes[r]->ir)
                                 : scene_.controller->step(lanes[r]->ir);
    commands[r] = healthy_ ? law : apply_fault(law, scene_.fault);
    lanes[r]->motor.set_command(commands[r], lanes[r]->rng);
  }
  const double dt = scene_.fidelity.dt_s;
  for (int j = 0; j < steps_per_control_; ++j) {
    for (RolloutState* r : lanes) {
      r->motor.advance();
      double v, w;
      velocity_.apply(r->motor.left_rad_s(), r->motor.right_rad_s(), v, w);
      advance_arc(r->pose, r->heading, v, w, dt);
      keep_inside(r->pose);
    }
  }
}

Pose2 KinematicSimulator::rollout(const Pose2& start, std::int64_t control_steps,
                                  std::uint64_t seed, std::uint64_t stream,
                                  std::vector<TraceRow>* trace) const {
  RolloutState state(*this, start, seed, stream);
  RolloutState* const lane[1] = {&state};
  WheelCommand command[1];
  for (std::int64_t k = 0; k < control_steps; ++k) {
    sense(lane, k);
    act(lane, command);
    if (trace != nullptr) trace->push_back({k + 1, state.pose, state.ir, command[0]});
  }
  return state.pose;
}

void KinematicSimulator::rollouts(const Pose2& start, std::int64_t control_steps,
                                  std::uint64_t seed, std::uint64_t first_stream, int count,
                                  Pose2* out) const {
  // Two rollouts at a time as two lanes, an odd one alone. Running two side by side measured 53
  // against 60 ns per robot-step one at a time, and interleaving them per operation rather than
  // per phase (one rollout's readings, then the other's) 51 against 53.
  int first = 0;
  for (; first + 2 <= count; first += 2) {
    RolloutState a(*this, start, seed, first_stream + std::uint64_t(first));
    RolloutState b(*this, start, seed, first_stream + std::uint64_t(first + 1));
    RolloutState* const lanes[2] = {&a, &b};
    WheelCommand commands[2];
    for (std::int64_t k = 0; k < control_steps; ++k) {
      sense(lanes, k);
      act(lanes, commands);
    }
    out[first] = a.pose;
    out[first + 1] = b.pose;
  }
  if (first < count)
    out[first] = rollout(start, control_steps, seed, first_stream + std::uint64_t(first), nullptr);
}

}  // namespace foresight
