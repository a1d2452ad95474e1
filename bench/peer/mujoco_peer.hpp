#pragma once
// The MuJoCo peer: the scene of foresight's `dynamic` preset built in MuJoCo (Debian's
// libmujoco 2.2.2), as a user who picked MuJoCo instead would build it, so that the benchmark
// suite can time both in the same run. A benchmark dependency only: nothing outside bench/
// includes this header or links MuJoCo.
//
// The model is MJCF text generated from foresight's own values, never a hand-written file:
// - robot (RobotModel from the URDF, wheel geometry from the calibration when it has one):
//   a free chassis whose frame sits on the wheel axle, with the URDF body's mass and inertia, a
//   cylinder of the body's footprint radius spanning the body mesh's height; two wheels (their
//   URDF cylinders, masses and inertias) on hinges about the axle, each driven by a MuJoCo
//   `velocity` actuator (force = kv (ctrl - qdot), limited to the same torque as foresight's
//   rigid-body wheels); the chassis starts pitched back about the axle to where its rear rim
//   rests on the floor, as a two-wheeled robot with its centre of mass above the axle does;
// - IR sensors: for N rays a sensor, N `rangefinder` sensors on sites at the sensor's mounting
//   point, site j's z axis along ray j of foresight's ray fan (make_ray_fan: angle phi_j plus
//   the mounting error); cutoff at the ray model's range;
// - arena: the floor plane and the circular wall as `wall_segments` boxes whose inner faces are
//   tangent to the wall circle (MuJoCo collides with a mesh's convex hull, so a concave wall
//   must be built from convex pieces); the surface of each box is the arena's surface at the
//   box's azimuth;
// - friction: each robot geom has priority over the scenery, so that its coefficient is the
//   contact's (tyres kTyreFriction on a floor of kFloorFriction = 1, as Bullet's product rule
//   gives, body kBodyFriction);
// - clock: MuJoCo's timestep is the preset's physics step h = dt / substeps, implicit
//   integrator (stable for the velocity servos' damping), 10 ms control.
//
// Each control step the rangefinders are evaluated when the sensors refresh (the preset's
// 64 Hz; MuJoCo's own sensor pass is disabled in mj_step so that, as in foresight, rays are not
// cast at every physics step), by the call MuJoCo's rangefinder itself makes
// (mj_ray from the site along its z axis, excluding the site's body). Distance d_j of ray j
// becomes the RayHit of foresight's ray model: cos of incidence from the wall circle's normal
// at the hit point, n = -p / |p|, cos(alpha_j) = |u_j . p| / |p|, reflectance of the hit box's
// surface from the calibration; then the controller (the scene's, normally
// ObstacleAvoidanceController) gives the command, the fault is applied, and foresight's motor
// model (MotorResponse: noise, limit and lag) gives the wheel speed targets the actuators track
// at every physics step. Noise comes from foresight's Rng streams, so a rollout is a pure
// function of (start, steps, seed, stream).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "foresight/model/scene.hpp"
#include "foresight/rollout/simulator.hpp"

struct mjData_;

namespace foresight {
class Rng;
}  // namespace foresight

namespace foresight::bench {

/// How the peer builds its MuJoCo model.
struct MujocoPeerSettings {
  int rays_per_sensor = 7;  ///< rangefinders per IR sensor (the ray fan's N)
  int wall_segments = 128;  ///< boxes approximating the wall circle
  /// Velocity servo gain kv (N m s / rad): the wheel speed error is corrected with a time
  /// constant of about I_eff / kv, a few ms for the e-puck's effective inertia.
  double servo_gain_nm_s = 0.02;
};

/// A foresight::Simulator backed by MuJoCo. Holds the compiled mjModel (immutable, shared by
/// all rollouts and threads); each rollout makes its own mjData.
class MujocoPeer final : public Simulator {
 public:
  /// Builds the model for `scene` (the peer keeps a copy). The scene's fidelity gives
  /// the physics step (dt / substeps) and sensor refresh. Throws InputError when the calibration
  /// lacks an `ir_ray` section or a wall surface has no reflectance, when the arena is not the
  /// closed circle of a kinematic model, or when MuJoCo refuses the generated model.
  MujocoPeer(const Scene& scene, const MujocoPeerSettings& settings);
  ~MujocoPeer() override;

  Pose2 rollout(const StartPose& start, std::int64_t control_steps, std::uint64_t seed,
                std::uint64_t stream, std::vector<TraceRow>* trace) const override;
  /// Throws InputError unless the pose is finite and the body lies inside the wall circle.
  void check_start(const Pose2& pose) const override;

  /// The MJCF text the model was compiled from.
  const std::string& mjcf() const { return mjcf_; }
  /// MuJoCo's version string (e.g. "2.2.2").
  static std::string mujoco_version();

  struct Model;
  const Model& model() const { return *model_; }
  const Scene& scene() const { return scene_; }

 private:
  const Scene scene_;
  std::string mjcf_;
  std::unique_ptr<Model> model_;
};

/// One MuJoCo world of the peer (its own mjData), placed at a start pose: what a rollout steps,
/// exposed so that micro-benchmarks can time one physics step or one sensor reading.
class MujocoPeerWorld {
 public:
  /// The robot at `start`, resting on its wheels and rear rim, at rest; kinematics computed.
  MujocoPeerWorld(const MujocoPeer& peer, const Pose2& start);
  ~MujocoPeerWorld();
  MujocoPeerWorld(const MujocoPeerWorld&) = delete;
  MujocoPeerWorld& operator=(const MujocoPeerWorld&) = delete;

  /// Noisy readings of the eight sensors from the rangefinders at the current site frames.
  void read_sensors(foresight::Rng& rng, ProximityReadings& out) const;
  /// Sets the robot rolling with its wheels at (left, right) rad/s: the chassis at the body
  /// velocity they give, the wheels spinning so; kinematics recomputed.
  void set_motion(double left_rad_s, double right_rad_s);
  /// One MuJoCo step (mj_step) with the wheel servos' targets (rad/s, left, right).
  void physics_step(double left_rad_s, double right_rad_s);
  /// The axle midpoint's floor position and the heading of the chassis' x axis.
  Pose2 pose() const;

 private:
  const MujocoPeer& peer_;
  mjData_* d_;
};

/// The MJCF text of the peer's model for `scene` (see the file comment).
std::string peer_mjcf(const Scene& scene, const MujocoPeerSettings& settings);

}  // namespace foresight::bench
