#pragma once
// The minimal model's simulator: 2D differential-drive kinematics in a circular arena, with the
// distance-only lookup IR model (fidelity dynamics = kinematic, sensor = lookup).
//
// Motion, per simulation step dt with wheel speeds omega_L, omega_R (rad/s):
//   v = r (omega_L + omega_R) / 2,  w = r (omega_R - omega_L) / b
//   x += v dt sinc(w dt / 2) cos(theta + w dt / 2),  y likewise with sin,  theta += w dt
// (the exact arc). Each wheel's speed is its command plus U(-a, a) steps/s, drawn once per
// 10 ms control step, clamped to the motor limit. The wall is a hard boundary: a body that would
// cross the circle of radius R - body_radius is put back on it, radially (it slides).
#include "foresight/simulator.hpp"

namespace foresight {

class Rng;

class KinematicSimulator final : public Simulator {
 public:
  /// Throws InputError unless the scene's fidelity is kinematic with the lookup sensor model.
  explicit KinematicSimulator(const Scene& scene);

  Pose2 rollout(const Pose2& start, std::int64_t control_steps, std::uint64_t seed,
                std::uint64_t stream, std::vector<TraceRow>* trace) const override;
  void check_start(const Pose2& pose) const override;

  /// Noisy readings of all sensors at `pose` (draws 8 numbers from `rng` when noise is on).
  void read_sensors(const Pose2& pose, Rng& rng, ProximityReadings& out) const;

 private:
  const Scene& scene_;
  double rad_per_step_;       // wheel angle per motor step
  double free_radius_m_;      // the robot centre stays within this radius
  double far_radius_m_;       // beyond this no sensor ray can reach the table's last distance
  int steps_per_control_;
};

}  // namespace foresight
