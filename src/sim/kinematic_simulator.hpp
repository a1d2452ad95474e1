#pragma once
#include <array>
// The kinematic fidelities' simulator (dynamics = kinematic): planar differential-drive motion
// (sim/planar_motion.hpp: motor noise, limit and lag, the exact arc) in a circular arena, with
// either IR model:
// - sensor = lookup (preset `minimal`, the paper's model): one ray per sensor against the wall
//   circle of radius R, read through the distance-only lookup table (foresight/ir_lookup.hpp);
//   it cannot see obstacles, so it refuses an arena that has any;
// - sensor = ray (preset `raycast`): cones of rays cast with Bullet against the wall's and the
//   obstacles' triangles (sim/bullet/ir_sensors.hpp), the angle- and reflectance-aware response
//   of foresight/ir_ray_model.hpp.
// Each wheel's speed is its command plus U(-a, a) steps/s, drawn once per 10 ms control step,
// clamped to the motor limit and lagged. The wall is a hard boundary: a body that would cross
// the circle of radius R - body_radius is put back on it, radially (it slides). Upright box and
// cylinder obstacles are hard too: a body that would overlap one is pushed out of it the
// shortest way; mesh or tilted obstacles, and a wall that is not a closed circle, are refused
// (they need the rigid-body dynamics).
#include <memory>
#include <vector>

#include "foresight/simulator.hpp"
#include "sim/arena_geometry.hpp"
#include "sim/planar_motion.hpp"

namespace foresight {

class Rng;
class IrSensors;

class KinematicSimulator final : public Simulator {
 public:
  /// Throws InputError unless the scene's fidelity has kinematic dynamics and the arena is one
  /// it can represent (see above); the ray model also needs a calibration with `ir_ray`.
  explicit KinematicSimulator(const Scene& scene);
  ~KinematicSimulator() override;

  Pose2 rollout(const Pose2& start, std::int64_t control_steps, std::uint64_t seed,
                std::uint64_t stream, std::vector<TraceRow>* trace) const override;
  void check_start(const Pose2& pose) const override;

  /// Noisy readings of all sensors at `pose` (draws 8 numbers from `rng` when noise is on).
  void read_sensors(const Pose2& pose, Rng& rng, ProximityReadings& out) const;

 private:
  void read_lookup_sensors(const Pose2& pose, Rng& rng, ProximityReadings& out) const;
  void keep_inside(Pose2& pose) const;

  const Scene& scene_;
  WheelGeometry wheels_;
  double free_radius_m_;  // the robot centre stays within this radius
  double far_radius_m_;   // beyond this no sensor ray can reach the table's last distance
  std::array<double, kIrSensorCount> mount_cos_{};  // cos and sin of each sensor's heading
  std::array<double, kIrSensorCount> mount_sin_{};
  int steps_per_control_;
  std::vector<ObstacleFootprint> obstacles_;
  std::unique_ptr<const IrSensors> rays_;  // the ray model's sensors; null for the lookup model
};

/// Throws InputError unless a fidelity with the ray sensor model can use the scene's
/// calibration: it must hold an `ir_ray` section (the defaults of IrRayModel are no robot's).
void require_ray_calibration(const Scene& scene);

}  // namespace foresight
