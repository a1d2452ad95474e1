#pragma once
// The rigid-body fidelity (dynamics = rigid_body, preset `dynamic`): the URDF robot in a Bullet
// world, driven by its wheels.
//
// Bodies (from the URDF, through RobotModel): the chassis, the base link's collision mesh as a
// convex hull (shrunk by the margin, btConvexHullComputer, so that hull plus margin is the mesh)
// with the mass and inertia of the base link and every link fixed to it; and two wheels with
// their own masses and inertias, joined to it by hinges about the axle. A wheel meets the floor
// as the sphere of its radius about its centre: on a flat floor that touches where the URDF's
// cylinder does, below the axle, but with one clean contact (Bullet's cylinder-on-plane contact
// jumps between the 3 mm tyre's two rims and steers the robot). The wheels meet only the floor;
// they lie inside the body's footprint, so walls and obstacles meet the body first. The floor is
// the plane z = 0; walls and mesh obstacles are static triangle meshes, box and cylinder
// obstacles Bullet's primitives (sim/bullet/scenery.hpp, shared read-only by every rollout).
// Coulomb friction mu = mu_a mu_b (Bullet's product rule; the constants below); a tyre's
// friction acts along its rolling direction and its axle.
//
// Motors: steppers. The motor model (rollout/planar_motion.hpp: command, noise, limit, first-order
// lag) gives each wheel's speed omega relative to the chassis at every physics step; the wheel's
// angle follows its integral (the step count): the hinge's velocity motor is driven at
//     omega + g (theta_ref - theta) / h,   g = kStepperGain,
// with at most kWheelTorqueLimitNm of torque, and an angle error beyond two motor steps is
// dropped (the stepper skips steps when the load overcomes it).
//
// Clock: each control period (10 ms) is steps_per_control_period(fidelity) steps of dt, each
// `substeps` physics steps of h = dt / substeps, every one a single btDiscreteDynamicsWorld
// step of exactly h (stepSimulation(h, 0): no accumulator, no interpolation); sequential
// impulses with the fidelity's solver_iterations (10 in the preset; at least 50 for the first 20
// steps: the solver starts cold). Each rollout builds its own world from the immutable model,
// so rollouts share no mutable state and a seed fixes the result bit for bit whatever the
// thread count.
//
// Start: the robot stands with its axle midpoint above the start position, its heading the
// start heading, on wheels of the calibrated effective radii, and (a two-wheeled robot whose
// body is clear of the floor tips) its chassis already pitched about the axle to where its hull
// rests on the floor: backwards when the centre of mass is above or behind the axle, forwards
// when it is ahead of it. Pose reported: the axle midpoint's horizontal position and the heading
// of the chassis' x axis on the floor.
//
// Swarms (swarm_rollout): one world per rollout holds every robot, each its own chassis and
// wheels as above, added in index order, then the replayed robots: each a kinematic body of the
// chassis hull, moved along its path (its pose interpolated over each control step), that
// pushes and is not pushed. Chassis meet chassis and replayed bodies with friction
// kBodyFriction. Robot j draws from stream s + j kRobotStreamStride what a robot alone draws
// from s, and has the scene's faults that name it or none. Every robot reads its sensors at the
// start of a control step; its rays see the walls, the obstacles and the other robots' shells
// (rollout/robot_shells.hpp through IrSensors: the calibrated shell's cylinder of 35.5 mm, as in
// every fidelity, at the others' poses then; contacts are the chassis'), never its own body. The
// solver takes a swarm's contacts and hinges robot by robot in index order: a robot that touches no
// other has the same bits whatever the others and their order; robots in contact depend on their
// indices too (at the solver's tolerance), on nothing else.
//
// Precision: Bullet runs in double (the Debian -float64 libraries): contacts of a 7 cm robot
// resolved to fractions of a millimetre, 0.5 mm margins, an 0.8 m arena, thousands of steps per
// rollout and the 1 mm agreement with the kinematic model over 10 s want the 16 digits; at three
// bodies the double build's cost is small.
#include <map>
#include <memory>

#include "control/fault_runtime.hpp"
#include "foresight/control/fault.hpp"
#include "foresight/rollout/simulator.hpp"

namespace foresight {

class IrSensors;
class Scenery;

/// Physical constants of the rigid-body model that are not calibration data (yet: the
/// calibration file has no field for them).
inline constexpr double kGravityMps2 = 9.81;
/// Each wheel's motor torque limit (N m): enough to accelerate and turn without saturating.
inline constexpr double kWheelTorqueLimitNm = 0.01;
inline constexpr double kTyreFriction = 1.0;  ///< rubber
inline constexpr double kBodyFriction = 0.3;  ///< plastic body on floor and walls
inline constexpr double kFloorFriction = 1.0;
inline constexpr double kSceneryFriction = 1.0;  ///< walls and obstacles
/// Collision margin of the chassis hull (Bullet's default, 4 cm, is larger than the wheels):
/// the hull is shrunk by it, so that hull plus margin is the mesh (its edges rounded by it). A
/// sphere is all margin: a tyre's is its radius.
inline constexpr double kRobotMarginM = 0.0005;

class RigidBodySimulator final : public Simulator {
 public:
  /// Builds the immutable model. Throws InputError when the fidelity is not rigid_body, when the
  /// robot lacks the masses a rigid-body model needs, or (ray model) when the calibration has
  /// no ir_ray section or a surface has no reflectance.
  explicit RigidBodySimulator(std::shared_ptr<const Scene> scene);
  /// The same for a copy of `scene`.
  explicit RigidBodySimulator(const Scene& scene);
  ~RigidBodySimulator() override;

  Pose2 rollout(const StartPose& start, std::int64_t control_steps, std::uint64_t seed,
                std::uint64_t stream, std::vector<TraceRow>* trace) const override;
  /// Throws InputError unless the pose is finite, the body there touches no wall or obstacle,
  /// and walls enclose it (a horizontal ray in each of 16 directions meets a wall).
  void check_start(const Pose2& pose) const override;
  /// Simulator::swarm_rollout: the robots together in one world (see above). Throws InputError
  /// for no robot, or for a swarm whose calibration has no reflectance for the shell
  /// (shell_reflectance, rollout/robot_shells.hpp).
  void swarm_rollout(const SwarmStart& start, std::int64_t control_steps, std::uint64_t seed,
                     std::uint64_t stream, Pose2* out,
                     std::vector<std::vector<TraceRow>>* traces) const override;
  /// Simulator::check_swarm_start (require_swarm_layout with the body's radius), and for a
  /// swarm a reflectance for the shell in the calibration (shell_reflectance).
  void check_swarm_start(const SwarmStart& start) const override;

  /// The chassis' rest pitch about the axle (rad, positive nose down) that starts use.
  double rest_pitch_rad() const;

  struct Model;

 private:
  /// The rollout of `start`'s robots (swarm_rollout), robot j's trace into *traces[j] when
  /// traces and traces[j] are not null.
  void simulate(const SwarmStart& start, std::int64_t control_steps, std::uint64_t seed,
                std::uint64_t stream, Pose2* out, std::vector<TraceRow>* const* traces) const;
  /// The schedule of the faults that hit robot `robot` (0-based).
  const FaultSchedule& faults_of(std::size_t robot) const;

  std::shared_ptr<const Scene> scene_;         // everything the rollouts read; they own it together
  ProcessNoise noise_;                         // what each rollout draws once (rollout_draw.hpp)
  std::map<int, FaultSchedule> robot_faults_;  // the faults of each robot a fault names
  FaultSchedule every_robot_faults_;           // of every other robot: those naming none
  std::shared_ptr<const Scenery> scenery_;
  std::unique_ptr<const IrSensors> sensors_;
  std::unique_ptr<const Model> model_;
};

}  // namespace foresight
