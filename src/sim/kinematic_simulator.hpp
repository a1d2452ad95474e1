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
#include <array>
#include <memory>
#include <vector>

#include "core/lanes.hpp"
#include "core/rng_lanes.hpp"
#include "foresight/control/fault.hpp"
#include "foresight/core/rng.hpp"
#include "foresight/rollout/rollout_draw.hpp"
#include "foresight/rollout/simulator.hpp"
#include "foresight/sensor/ir_lookup.hpp"
#include "rollout/arena_geometry.hpp"
#include "rollout/planar_motion.hpp"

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

  /// Noisy readings of all sensors at `pose` (draws 8 numbers from `rng` when noise is on).
  void read_sensors(const Pose2& pose, Rng& rng, ProximityReadings& out) const;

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
  /// Control step k of N lanes, in two phases: the readings (when the sensors refresh at k),
  /// then the commands and the motion, with commands[r] (when not null) the command lane r
  /// gave; the scene's faults act on both. Each lane does exactly what it would do alone; with
  /// N > 1 their arithmetic shares instructions (core/lanes.hpp) and their chains of dependent
  /// operations overlap.
  template <int N>
  void sense(Rollouts<N>& lanes, std::int64_t k) const;
  template <int N>
  void act(Rollouts<N>& lanes, std::int64_t k, WheelCommand* commands) const;
  /// The lookup model's readings `out` (whole counts) of N lanes at `poses`, drawing from
  /// `rng`. With `gains`, each lane's readings carry its drawn sensor gains.
  template <int N>
  void read_lookup_sensors(const PlanarLanes<N>& poses, RngLanes<N>& rng, SensorLanes<N>& out,
                           const SensorLanes<N>* gains) const;
  /// Puts each body back inside the wall circle (and out of obstacles).
  template <int N>
  void keep_inside(PlanarLanes<N>& poses) const;
  void keep_inside_slow(Pose2& pose) const;
#if FORESIGHT_HAS_AVX2_LANES
  /// Eight rollouts side by side in AVX2 registers (where avx2_), their endpoints
  /// into out[0..7].
  void rollouts8(const StartPose& start, std::int64_t control_steps, std::uint64_t seed,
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
  FaultSchedule faults_;                            // the scene's faults, by run time
  bool healthy_;                                    // the scene has no fault
  bool every_step_;       // the sensors refresh at every control step (no refresh rate)
  ProcessNoise noise_;    // what each rollout draws once (rollout_draw.hpp)
  bool ir_gains_;         // the rollouts draw sensor gains
  bool gains_drift_;      // the wheels' gains drift (WheelGainDrift)
  double free_radius_m_;  // the robot centre stays within this radius
  std::array<LookupSensor, kIrSensorCount> lookup_{};
  LookupReach reach_;
  int steps_per_control_;
  std::vector<ObstacleFootprint> obstacles_;
  std::unique_ptr<const IrSensors> rays_;  // the ray model's sensors; null for the lookup model
  bool avx2_ = false;  // the CPU has AVX2: rollouts run eight side by side, else two
};

}  // namespace foresight
