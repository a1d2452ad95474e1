#pragma once
// The kinematic fidelities' simulator (dynamics = kinematic): planar differential-drive motion
// (rollout/planar_motion.hpp: motor noise, limit and lag, the exact arc) in a circular arena, with
// either IR model:
// - sensor = lookup (preset `minimal`, the paper's model): one ray per sensor against the wall
//   circle of radius R, read through the distance-only lookup table
//   (foresight/sensor/ir_lookup.hpp); it cannot see obstacles, so it refuses an arena that has any;
// - sensor = ray (preset `raycast`): cones of rays cast with Bullet against the wall's and the
//   obstacles' triangles (rollout/ir_sensors.hpp), the angle- and reflectance-aware response
//   of foresight/sensor/ir_ray_model.hpp.
// Each wheel's speed is its command plus U(-a, a) steps/s, drawn once per 10 ms control step,
// clamped to the motor limit and lagged. The wall is a hard boundary: a body that would cross
// the circle of radius R - body_radius is put back on it, radially (it slides). Upright box and
// cylinder obstacles are hard too: a body that would overlap one is pushed out of it the
// shortest way; mesh or tilted obstacles, and a wall that is not a closed circle, are refused
// (they need the rigid-body dynamics).
//
// Swarms (swarm_rollout, swarm_rollouts): every robot of a rollout has its own state (pose,
// motors, controller, streams: robot j draws from stream s + j * kRobotStreamStride all that a
// robot alone draws from s) and its own faults (Faults::of_robot(j)). A control step senses
// every robot at the poses where the step starts, then commands every robot, then runs the
// physics sub-steps, each of them moving every robot and then resolving the contacts.
// - Shells (sensing): each other robot is the calibrated shell of rollout/robot_shells.hpp, a
//   vertical circle of radius kEpuckShellRadiusM (35.5 mm, sensor/epuck_shell.hpp), the same
//   in every fidelity; contacts below keep the body's radius r = body_radius_m (35.0 mm). A
//   sensor sees the nearest of the wall, the obstacles and the shells of the other robots
//   (simulated at their poses, replayed at their paths' pose of the step). The lookup model
//   takes the ray along the sensor's axis (the hit of sensor/ray_circle.hpp, in lanes); when a
//   shell is the nearest hit, at distance d within the table's reach, the sensor reads the
//   table at d through shell_lookup_reading (rollout/robot_shells.hpp: the reflected part scaled
//   by rho = reflectance(epuck_shell) / reflectance(the table's surface), the rule IrSensors'
//   lookup model follows too). The ray model casts its rays at the shells too (IrSensors,
//   ShellCircles: see_shells), each hit with the shell's reflectance and its incidence angle,
//   through the wall's response. A robot whose sensors cannot reach a shell (centres farther
//   apart than the sensors' reach plus the shell's radius) does not test it.
// - Contacts (kinematic: positions only, headings unchanged): after each physics sub-step, every
//   pair of robots whose centres are closer than 2 r, at distance d along the unit vector n from
//   one to the other, is pushed apart along n by (2 r - d) / 2 each; a replayed robot is not
//   pushed, and the simulated one takes all of 2 r - d. Each pass computes every push from the
//   positions before it (Jacobi) and sums each robot's pushes in the order of the other robots'
//   indices, then puts each pushed robot back inside the wall and out of the obstacles; passes
//   repeat while robots overlap, at most kContactPasses. A replayed robot's centre during the
//   sub-steps of control step k runs linearly from its path's pose k to pose k + 1 (held past
//   the end). The drawn starts are resolved the same way before the first step. Centres that
//   coincide part along x (the lower index towards -x). A robot pressed against the wall or an
//   obstacle by a replayed robot keeps what overlap the passes cannot remove (the path goes
//   where it goes). Every pair is tested (a distance test in lanes, each step): cheap for the
//   swarms of the recorded runs (5 to 8 robots), though not a grid for large swarms.
#include <array>
#include <memory>
#include <utility>
#include <vector>

#include "control/fault_runtime.hpp"
#include "core/lanes.hpp"
#include "core/rng.hpp"
#include "core/rng_lanes.hpp"
#include "foresight/control/fault.hpp"
#include "foresight/rollout/simulator.hpp"
#include "foresight/sensor/ir_lookup.hpp"
#include "rollout/arena_geometry.hpp"
#include "rollout/planar_motion.hpp"
#include "rollout/rollout_draw.hpp"

namespace foresight {

class IrSensors;

class KinematicSimulator final : public Simulator {
 public:
  /// Throws InputError unless the scene's fidelity has kinematic dynamics and the arena is one
  /// it can represent (see above); the ray model also needs a calibration with `ir_ray`.
  explicit KinematicSimulator(std::shared_ptr<const Scene> scene);
  /// The same for a copy of `scene`.
  explicit KinematicSimulator(const Scene& scene)
      : KinematicSimulator(std::make_shared<const Scene>(scene)) {}
  ~KinematicSimulator() override;

  Pose2 rollout(const StartPose& start, std::int64_t control_steps, std::uint64_t seed,
                std::uint64_t stream, std::vector<TraceRow>* trace) const override;
  void rollouts(const StartPose& start, std::int64_t control_steps, std::uint64_t seed,
                std::uint64_t first_stream, int count, Pose2* out) const override;
  void check_start(const Pose2& pose) const override;
  void swarm_rollout(const SwarmStart& start, std::int64_t control_steps, std::uint64_t seed,
                     std::uint64_t stream, Pose2* out,
                     std::vector<std::vector<TraceRow>>* traces) const override;
  /// Runs them side by side as rollouts() does (lanes()), each with the bits of swarm_rollout.
  void swarm_rollouts(const SwarmStart& start, std::int64_t control_steps, std::uint64_t seed,
                      std::uint64_t first_stream, int count, Pose2* out) const override;
  /// require_swarm_layout with the body radius; a swarm (more than one robot, replayed ones
  /// counted) also needs the shell's reflectance in the calibration (ir_ray, `epuck_shell`).
  void check_swarm_start(const SwarmStart& start) const override;

  /// Noisy readings of all sensors at `pose` (draws 8 numbers from `rng` when noise is on), with
  /// the shells of robots at `others` in view (a swarm's sensing; see above).
  void read_sensors(const Pose2& pose, Rng& rng, ProximityReadings& out,
                    const std::vector<Pose2>& others = {}) const;

  /// Most contact passes after a physics sub-step (see above).
  static constexpr int kContactPasses = 16;

  /// How many rollouts rollouts() runs side by side: 8 where the CPU has AVX2 (Lanes<8>: two
  /// registers of four), else 2. Which never changes a result's bits.
  int lanes() const { return avx2_ ? 8 : 2; }

 private:
  /// Eight values of N lanes: sensor i's in element i (readings, gains).
  template <int N>
  using SensorLanes = std::array<Lanes<N>, kIrSensorCount>;
  /// Everything N rollouts that run side by side (the lanes) change as they run.
  template <int N>
  struct Rollouts;
  /// The centre of a shell, lane by lane. Aligned for AVX: heap storage of Lanes is only
  /// 16-byte aligned by default, and AVX2 code loads them with aligned instructions.
  template <int N>
  struct alignas(32) ShellCentre {
    Lanes<N> x_m, y_m;
  };
  /// The centres of the shells one robot's sensors may see (count of them), and room for
  /// `count` centres of one lane (the ray model's).
  template <int N>
  struct ShellLanes {
    const ShellCentre<N>* centres = nullptr;
    int count = 0;
    double* lane_x_m = nullptr;
    double* lane_y_m = nullptr;
  };
  /// Room for the contacts of one lane of a swarm of R robots.
  struct ContactLane {
    std::vector<double> x, y, theta, push_x, push_y;
    std::vector<char> pushed;
  };
  /// Every robot of N swarm rollouts side by side (lane r: rollout r), and the replayed ones.
  template <int N>
  struct Swarm;
  /// N swarm rollouts of `start` side by side, lane r stream first_stream + r: robot j's end
  /// into out[r * R + j]; with `traces` (N = 1), each robot's trace.
  template <int N>
  void run_swarm(const SwarmStart& start, std::int64_t control_steps, std::uint64_t seed,
                 std::uint64_t first_stream, Pose2* out,
                 std::vector<std::vector<TraceRow>>* traces) const;
  /// Control step k of a swarm: every robot senses, then is commanded, then the sub-steps move
  /// them all and resolve their contacts. commands[j * N + r] (when not null): the command of
  /// robot j in lane r.
  template <int N>
  void swarm_step(Swarm<N>& swarm, std::int64_t k, WheelCommand* commands) const;
  /// The shells robot j's sensors may see at step k (in swarm.shells).
  template <int N>
  ShellLanes<N> shells_in_reach(Swarm<N>& swarm, std::size_t j, std::int64_t k) const;
  /// Resolves the contacts of the swarm's robots with each other and with the replayed ones,
  /// whose centres are at swarm.fixed_x_m, fixed_y_m (see above).
  template <int N>
  void resolve_contacts(Swarm<N>& swarm) const;
  /// resolve_contacts for one lane: the robots' poses in `lane` (x, y changed), the replayed
  /// robots' centres at fixed_x_m, fixed_y_m.
  void resolve_lane_contacts(ContactLane& lane, const std::vector<double>& fixed_x_m,
                             const std::vector<double>& fixed_y_m) const;
  /// Throws InputError unless the calibration holds the shell's reflectance (a swarm's need).
  void require_shell_reflectance() const;
  /// The fault schedule of robot j of a swarm (0: a robot alone).
  const FaultSchedule& faults_of(std::size_t j) const;
  /// Control step k of N lanes, in two phases: the readings (when the sensors refresh at k),
  /// then the commands and the motion, with commands[r] (when not null) the command lane r
  /// gave; the scene's faults act on both. Each lane does exactly what it would do alone; with
  /// N > 1 their arithmetic shares instructions (core/lanes.hpp) and their chains of dependent
  /// operations overlap.
  /// `shells` (when not null): the other robots' shells in view.
  template <int N>
  void sense(Rollouts<N>& lanes, std::int64_t k, const ShellLanes<N>* shells = nullptr) const;
  template <int N>
  void act(Rollouts<N>& lanes, std::int64_t k, WheelCommand* commands) const;
  /// act in two parts: the commands and the motors' targets, then one physics sub-step.
  template <int N>
  void command(Rollouts<N>& lanes, std::int64_t k, WheelCommand* commands) const;
  template <int N>
  void move(Rollouts<N>& lanes) const;
  /// The lookup model's readings `out` (whole counts) of N lanes at `poses`, drawing from
  /// `rng`. With `gains`, each lane's readings carry its drawn sensor gains; with kShells, the
  /// sensors also see the shells `shells`.
  template <int N, bool kShells = false>
  void read_lookup_sensors(const PlanarLanes<N>& poses, RngLanes<N>& rng, SensorLanes<N>& out,
                           const SensorLanes<N>* gains,
                           const ShellLanes<N>* shells = nullptr) const;
  /// The shells' part of the lookup model: where the nearest shell along a sensor's axis is
  /// nearer than the wall (wall_m: the wall's distance, +inf beyond reach), its reading and
  /// half-width replace those of the wall (see above).
  template <int N>
  void see_shells(const PlanarLanes<N>& poses, const ShellLanes<N>& shells,
                  const SensorLanes<N>& wall_m, SensorLanes<N>& reading,
                  SensorLanes<N>& amplitude) const;
  /// The ray model's readings of lane r with the shells of `shells` in view that lane r's
  /// sensors can reach.
  template <int N>
  void read_ray_sensors(const Pose2& pose, int r, const ShellLanes<N>* shells, Rng& rng,
                        ProximityReadings& out,
                        const std::array<double, kIrSensorCount>* gains) const;
  /// Puts each body back inside the wall circle (and out of obstacles).
  template <int N>
  void keep_inside(PlanarLanes<N>& poses) const;
  void keep_inside_slow(Pose2& pose) const;
#if FORESIGHT_HAS_AVX2_LANES
  /// Eight rollouts side by side in AVX2 registers (where avx2_), their endpoints
  /// into out[0..7].
  void rollouts8(const StartPose& start, std::int64_t control_steps, std::uint64_t seed,
                 std::uint64_t first_stream, Pose2* out) const;
  /// The same for eight swarm rollouts (run_swarm<8>).
  void swarm_rollouts8(const SwarmStart& start, std::int64_t control_steps, std::uint64_t seed,
                       std::uint64_t first_stream, Pose2* out) const;
#endif

  /// What the lookup model needs of one sensor: its mount m (robot frame), axis e = (cos, sin)
  /// of its heading, m.e, |m|^2, the end of its reach w = m + reach e and |w|^2 - R^2 (R: the
  /// wall), each splat for the lanes; and its table (its segments, read in every lane at
  /// once, when the table is evenly spaced).
  struct LookupSensor {
    Splat cos_h{1.0}, sin_h{0.0};
    Splat x_m, y_m;
    Splat m_dot_e_m;
    Splat m2_m2;
    Splat end_x_m, end_y_m, end2_minus_wall2_m2;
    const IrLookupTable* table = nullptr;
    IrLookupTable::EvenSegments even;  // its segments, when evenly spaced
  };
  /// The reading and noise half-width of each sensor beyond its reach (counts).
  struct LookupReach {
    std::array<double, kIrSensorCount> far_reading{}, far_noise{};
    /// No sensor reaches the wall while the robot centre is within this radius of the arena
    /// centre, squared (-1 when no radius is that small).
    double all_beyond_radius2_m2 = -1.0;
  };
  std::shared_ptr<const Scene> scene_;  // everything the rollouts read; they own it together
  WheelGeometry wheels_;
  BodyVelocityFactors velocity_;
  MotorSettings motor_;
  const ObstacleAvoidanceController* braitenberg_;  // the scene's controller when it is that one
  FaultSchedule faults_;  // the faults of robot 0 (a robot alone), by run time
  // The faults of the robots that a fault names (Fault::robot, increasing), and of the others.
  std::vector<std::pair<int, FaultSchedule>> named_faults_;
  FaultSchedule every_robot_faults_;
  bool every_step_;       // the sensors refresh at every control step (no refresh rate)
  ProcessNoise noise_;    // what each rollout draws once (rollout_draw.hpp)
  bool ir_gains_;         // the rollouts draw sensor gains
  bool gains_drift_;      // the wheels' gains drift (WheelGainDrift)
  double free_radius_m_;  // the robot centre stays within this radius
  std::array<LookupSensor, kIrSensorCount> lookup_{};
  LookupReach reach_;
  std::array<double, kIrSensorCount> lookup_reach_m_{};  // each table's last distance
  bool has_shell_reflectance_;    // the calibration holds the shell's reflectance
  double shell_reflectance_ = 1;  // the sensor model's (shell_reflectance: ray, or lookup's rho)
  double lookup_sees_m_ = 0;      // a shell farther than this from the centre is out of sight
  double rays_see_m_ = 0;         // the same for the ray model
  int steps_per_control_;
  std::vector<ObstacleFootprint> obstacles_;
  std::unique_ptr<const IrSensors> rays_;  // the ray model's sensors; null for the lookup model
  bool avx2_ = false;  // the CPU has AVX2: rollouts run eight side by side, else two
};

}  // namespace foresight
