#include "sim/bullet/rigid_body_simulator.hpp"

#include <BulletCollision/CollisionDispatch/btSimulationIslandManager.h>
#include <LinearMath/btConvexHullComputer.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <sstream>
#include <utility>
#include <vector>

#include "core/rng.hpp"
#include "foresight/core/error.hpp"
#include "rollout/arena_geometry.hpp"
#include "rollout/ir_sensors.hpp"
#include "rollout/planar_motion.hpp"
#include "rollout/robot_shells.hpp"
#include "rollout/rollout_draw.hpp"
#include "rollout/swarm_start.hpp"
#include "sim/bullet/scenery_impl.hpp"

namespace foresight {
namespace {

// Collision groups: a robot's parts meet the floor and the scenery, not each other; in a swarm
// its chassis meets the other robots' chassis and the replayed robots' bodies too.
constexpr int kSceneryGroup = 1 << 6;
constexpr int kFloorGroup = 1 << 7;
constexpr int kChassisGroup = 1 << 8;
constexpr int kWheelGroup = 1 << 9;
constexpr int kReplayedGroup = 1 << 10;
constexpr int kRobotGroups = kChassisGroup | kWheelGroup;
constexpr int kShellGroups = kChassisGroup | kReplayedGroup;

/// The steppers' position loop: the fraction of a wheel's angle error corrected per physics
/// step, and the error beyond which the motor skips steps (two steps of a 1000-step turn).
constexpr double kStepperGain = 0.3;
constexpr double kStepperSlipRad = 2.0 * 2.0 * M_PI / 1000.0;

/// Sequential-impulse iterations per physics step: the fidelity's solver_iterations (10 in the
/// preset: at 8 the tyres of a robot driving straight at 45 degrees to the world axes already
/// creep sideways; 10 keep it within 0.01 mm of the kinematic path over 3 s). The first
/// kWarmupSteps steps use at least kWarmupIterations (a cold start).
constexpr int kWarmupSteps = 20;
constexpr int kWarmupIterations = 50;

/// Tags a tyre's collision object (user index 2); its user index is the axis of its body frame
/// along the axle.
constexpr int kTyreTag = 0x7e7e;

/// Tags a robot's body (user index 2) in a swarm: a chassis, or a replayed robot's body.
constexpr int kShellTag = 0x5e11;

/// Tags `body` as a robot's body that other robots meet (kShellTag), with its contacts passed
/// to contact_friction.
void mark_shell(btCollisionObject& body) {
  body.setUserIndex2(kShellTag);
  body.setCollisionFlags(body.getCollisionFlags() | btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
}

/// Bullet's contact-added callback: a tyre's friction acts along its rolling direction and its
/// axle, not along directions fixed in the world. (Sequential impulses converge slowly on a
/// light wheel between a heavy body and the floor when its two friction rows are coupled, and at
/// 10 iterations a robot heading 45 degrees from the world axes then starts to spin.) Two robots'
/// bodies meet with the friction of plastic on plastic, kBodyFriction (Bullet's product rule
/// would give its square). It only writes the contact point it is given.
bool contact_friction(btManifoldPoint& cp, const btCollisionObjectWrapper* a, int, int,
                      const btCollisionObjectWrapper* b, int, int) {
  if (a->getCollisionObject()->getUserIndex2() == kShellTag &&
      b->getCollisionObject()->getUserIndex2() == kShellTag) {
    cp.m_combinedFriction = kBodyFriction;
    return false;
  }
  const btCollisionObject* tyre = a->getCollisionObject();
  if (tyre->getUserIndex2() != kTyreTag) tyre = b->getCollisionObject();
  if (tyre->getUserIndex2() != kTyreTag) return false;
  const btVector3 axle = tyre->getWorldTransform().getBasis().getColumn(tyre->getUserIndex());
  const btVector3& n = cp.m_normalWorldOnB;
  btVector3 rolling = axle.cross(n);
  if (rolling.length2() < 1e-12) return false;  // the tyre lies on its side: keep Bullet's
  rolling.normalize();
  cp.m_lateralFrictionDir1 = rolling;
  cp.m_lateralFrictionDir2 = n.cross(rolling);
  cp.m_contactPointFlags |= BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED;
  return false;
}

/// A rigid part as Bullet wants it: a frame at its centre of mass along its principal axes.
struct BodyFrame {
  double mass_kg = 0.0;
  btVector3 principal_moments{0, 0, 0};
  btTransform X_B;  ///< the frame in the robot frame B
};

BodyFrame principal_frame(const RigidInertia& in) {
  btMatrix3x3 tensor;
  for (int r = 0; r < 3; ++r)
    tensor[r] = btVector3(in.inertia_kg_m2[r][0], in.inertia_kg_m2[r][1], in.inertia_kg_m2[r][2]);
  btMatrix3x3 rotation;
  rotation.setIdentity();
  tensor.diagonalize(rotation, 1e-14, 64);  // old tensor = rotation * diagonal * rotation^T
  BodyFrame f;
  f.mass_kg = in.mass_kg;
  f.principal_moments = btVector3(tensor[0][0], tensor[1][1], tensor[2][2]);
  f.X_B = btTransform(rotation, btVector3(in.com_m[0], in.com_m[1], in.com_m[2]));
  return f;
}

RigidTransform to_rigid(const btTransform& t) {
  RigidTransform out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.rotation[r][c] = t.getBasis()[r][c];
    out.origin_m[r] = t.getOrigin()[r];
  }
  return out;
}

/// The pose of B for a planar pose, B's origin raised by `lift_m` (the effective wheels' radius
/// less the URDF's) and pitched about the axle (a rotation about B's y axis through the axle
/// point (0, 0, axle_height_m)).
btTransform body_pose(const Pose2& pose, double lift_m, double pitch_rad, double axle_height_m) {
  const btTransform planar(btQuaternion(btVector3(0, 0, 1), pose.theta_rad),
                           btVector3(pose.x_m, pose.y_m, lift_m));
  const btTransform up(btQuaternion(0, 0, 0, 1), btVector3(0, 0, axle_height_m));
  const btTransform pitch(btQuaternion(btVector3(0, 1, 0), pitch_rad), btVector3(0, 0, 0));
  return planar * up * pitch * up.inverse();
}

}  // namespace

struct RigidBodySimulator::Model {
  BodyFrame chassis;
  std::unique_ptr<btConvexHullShape> chassis_shape;
  std::array<BodyFrame, 2> wheel;
  std::array<std::unique_ptr<btCollisionShape>, 2> wheel_shape;
  std::array<btVector3, 2> pivot_B;      ///< each wheel's hinge point in B
  std::array<int, 2> wheel_axle_axis{};  ///< the axis of each wheel's body frame along its axle
  double axle_height_m = 0.0;            ///< the axle point's height in B (the URDF's)
  double lift_m = 0.0;  ///< B's origin above the floor at rest: mean wheel radius less the URDF's
  double rest_pitch_rad = 0.0;
  int steps_per_control = 1;
  int substeps = 1;
  int solver_iterations = 10;  ///< once warm (Fidelity::solver_iterations)
  double physics_step_s = 0.01;
};

namespace {

void require_mass(const std::string& robot, const char* part, const RigidInertia& in) {
  bool ok = in.mass_kg > 0.0;
  for (int k = 0; k < 3; ++k) ok = ok && in.inertia_kg_m2[k][k] > 0.0;
  if (!ok)
    throw InputError::in_file(robot,
                              std::string("the rigid-body dynamics needs the ") + part +
                                  "'s mass and inertia (an <inertial> with positive mass and "
                                  "moments)");
}

/// The chassis hull in the chassis' principal frame, shrunk by the margin so that hull plus
/// margin is the mesh.
std::unique_ptr<btConvexHullShape> chassis_hull(const RobotModel& robot, const BodyFrame& frame) {
  const btTransform to_body = frame.X_B.inverse();
  std::vector<double> coords;
  for (const auto& v : robot.body_mesh.vertices_m) {
    const btVector3 p = to_body * btVector3(v[0], v[1], v[2]);
    coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  }
  btConvexHullComputer hull;
  const btScalar shrunk = hull.compute(coords.data(), 3 * int(sizeof(double)),
                                       int(coords.size() / 3), kRobotMarginM, 0.25);
  auto shape = std::make_unique<btConvexHullShape>();
  shape->setMargin(shrunk > 0 ? shrunk : 0.0);
  for (int k = 0; k < hull.vertices.size(); ++k) shape->addPoint(hull.vertices[k], false);
  shape->recalcLocalAabb();
  return shape;
}

/// A wheel's tyre where it meets the floor: the sphere of the wheel's radius about its centre.
/// It touches a flat floor at the point below the axle, where the URDF cylinder does, but with
/// one clean contact (Bullet's cylinder-on-plane contact jumps between the two rims, which
/// steers a robot whose tyres are 3 mm wide).
std::unique_ptr<btCollisionShape> wheel_tyre(const std::string& robot, const BodyFrame& frame,
                                             double radius_m) {
  const btVector3 axle = frame.X_B.getBasis().transpose() * btVector3(0, 1, 0);
  if (std::abs(axle[axle.closestAxis()]) < 0.999)
    throw InputError::in_file(robot, "a wheel's principal axes of inertia must include its axle");
  auto shape = std::make_unique<btSphereShape>(radius_m);
  shape->setMargin(radius_m);  // a sphere is all margin: its radius
  return shape;
}

/// The pitch about the axle at which the chassis' lowest point (its hull with the margin, as
/// Bullet sees it) reaches the floor, tipping the way gravity does (backwards when the centre
/// of mass is above or behind the axle); 0 when the centre of mass hangs below the axle or the
/// body cannot reach the floor within 60 degrees.
double rest_pitch(const RobotModel& robot, const BodyFrame& chassis, const btConvexShape& hull,
                  double axle_height_m, double lift_m) {
  const double cx = robot.body_inertia.com_m[0], cz = robot.body_inertia.com_m[2] - axle_height_m;
  if (cz <= 0.0 && cx == 0.0) return 0.0;
  const double sign = cx > 0.0 ? 1.0 : -1.0;  // positive pitch: nose down
  const auto lowest = [&](double pitch) {
    const btTransform X_WC = body_pose({0.0, 0.0, 0.0}, lift_m, pitch, axle_height_m) * chassis.X_B;
    const btVector3 down = X_WC.getBasis().transpose() * btVector3(0, 0, -1);
    return (X_WC * hull.localGetSupportingVertex(down)).z();
  };
  if (lowest(0.0) <= 0.0) return 0.0;
  double lo = 0.0, hi = sign * M_PI / 3;
  if (lowest(hi) > 0.0) return 0.0;
  for (int it = 0; it < 60; ++it) {
    const double mid = (lo + hi) / 2;
    (lowest(mid) > 0.0 ? lo : hi) = mid;
  }
  return hi;
}

/// Room for the contacts, manifolds and constraint rows of each robot among walls, obstacles and
/// other robots, reserved when a rollout's world is built: Bullet grows these arrays when a step
/// needs more than any step before it did, and steps must not allocate.
constexpr int kReservedManifolds = 64;
constexpr int kReservedContactRows = 256;

/// Bullet's collision dispatcher with its manifold list reserved for `robots` robots.
class ReservedDispatcher final : public btCollisionDispatcher {
 public:
  ReservedDispatcher(btCollisionConfiguration* config, int robots) : btCollisionDispatcher(config) {
    m_manifoldsPtr.reserve(kReservedManifolds * robots);
  }
};

/// The key of a swarm's body (user index 3) and hinge (user constraint id) that orders its
/// contacts and constraints for the solver (ReservedSolver): a static object's is its index, the
/// parts of robot j (simulated, then replayed) are kPartKeyBase + 4 j + part (0 the chassis,
/// 1 and 2 the wheels or their hinges).
constexpr int kPartKeyBase = 1 << 20;
int part_key(int robot, int part) { return kPartKeyBase + 4 * robot + part; }

/// A contact manifold's place in the solver's order: its two bodies' keys, the larger first, so
/// that a robot's contacts with the scenery keep their order whatever the other robots.
std::pair<int, int> manifold_key(const btPersistentManifold* m) {
  const int a = m->getBody0()->getUserIndex3(), b = m->getBody1()->getUserIndex3();
  return {std::max(a, b), std::min(a, b)};
}

/// Bullet's sequential-impulse solver with its work arrays reserved for `robots` robots.
///
/// In a swarm (`canonical`) it solves the contacts and constraints in the order of their keys
/// (part_key), not in Bullet's: the world hands them over in the order of its pair cache and
/// manifold pool (hashed, swapped on removal) and of an unstable sort by island, which all
/// depend on every body in the world. Sequential impulses on bodies that do not touch never mix
/// (a row changes only its own two bodies; the scenery's are fixed), so in the keys' order a
/// robot that touches no other robot takes the same steps whatever the others: its bits do not
/// depend on them nor on their order. (A robot alone keeps Bullet's order: today's bits.)
class ReservedSolver final : public btSequentialImpulseConstraintSolver {
 public:
  ReservedSolver(int robots, bool canonical) : canonical_(canonical) {
    const int rows = kReservedContactRows * robots;
    m_tmpSolverBodyPool.reserve(16 * robots);
    m_tmpSolverContactConstraintPool.reserve(rows);
    m_tmpSolverNonContactConstraintPool.reserve(rows);
    m_tmpSolverContactFrictionConstraintPool.reserve(2 * rows);
    m_tmpSolverContactRollingFrictionConstraintPool.reserve(rows);
    m_orderTmpConstraintPool.reserve(rows);
    m_orderNonContactConstraintPool.reserve(rows);
    m_orderFrictionConstraintPool.reserve(2 * rows);
    m_tmpConstraintSizesPool.reserve(16 * robots);
    if (canonical_) {
      manifolds_.reserve(std::size_t(kReservedManifolds) * std::size_t(robots));
      constraints_.reserve(4 * std::size_t(robots));
    }
  }

  btScalar solveGroup(btCollisionObject** bodies, int body_count, btPersistentManifold** manifolds,
                      int manifold_count, btTypedConstraint** constraints, int constraint_count,
                      const btContactSolverInfo& info, btIDebugDraw* draw,
                      btDispatcher* dispatcher) override {
    if (!canonical_)
      return btSequentialImpulseConstraintSolver::solveGroup(
          bodies, body_count, manifolds, manifold_count, constraints, constraint_count, info, draw,
          dispatcher);
    manifolds_.assign(manifolds, manifolds + manifold_count);
    std::sort(manifolds_.begin(), manifolds_.end(),
              [](const btPersistentManifold* a, const btPersistentManifold* b) {
                return manifold_key(a) < manifold_key(b);
              });
    constraints_.assign(constraints, constraints + constraint_count);
    std::sort(constraints_.begin(), constraints_.end(),
              [](const btTypedConstraint* a, const btTypedConstraint* b) {
                return a->getUserConstraintId() < b->getUserConstraintId();
              });
    return btSequentialImpulseConstraintSolver::solveGroup(
        bodies, body_count, manifolds_.data(), manifold_count, constraints_.data(),
        constraint_count, info, draw, dispatcher);
  }

 private:
  bool canonical_;
  std::vector<btPersistentManifold*> manifolds_;  // this step's, in key order
  std::vector<btTypedConstraint*> constraints_;
};

/// A rigid body of `frame` and `shape` at X_WB * frame.X_B, never deactivated.
std::unique_ptr<btRigidBody> make_body(const BodyFrame& frame, const btCollisionShape& shape,
                                       const btTransform& X_WB, double friction) {
  btRigidBody::btRigidBodyConstructionInfo info(
      frame.mass_kg, nullptr, const_cast<btCollisionShape*>(&shape), frame.principal_moments);
  info.m_startWorldTransform = X_WB * frame.X_B;
  info.m_friction = friction;
  info.m_restitution = 0.0;
  // btRigidBody's constructor numbers bodies from a static counter (a debugging id, not
  // used in simulation): build bodies one thread at a time so that it is no data race.
  static std::mutex numbering;
  std::unique_ptr<btRigidBody> body;
  {
    const std::lock_guard<std::mutex> lock(numbering);
    body = std::make_unique<btRigidBody>(info);
  }
  body->setActivationState(DISABLE_DEACTIVATION);
  return body;
}

/// One simulated robot's parts in a rollout's world: the chassis and its two wheels on hinges,
/// driven by steppers. Adds them to `world` (chassis, left wheel and hinge, right wheel and
/// hinge) and takes them out again when destroyed.
class RobotBodies {
 public:
  /// `swarm`: the chassis meets other robots (simulated and replayed) too, with the friction of
  /// body on body. `index`: the robot's, for its parts' keys (part_key).
  RobotBodies(btDiscreteDynamicsWorld& world, const RigidBodySimulator::Model& model,
              const btTransform& X_WB, bool swarm, int index)
      : world_(world), model_(model) {
    chassis_ = make_body(model.chassis, *model.chassis_shape, X_WB, kBodyFriction);
    chassis_->setUserIndex3(part_key(index, 0));
    if (swarm) mark_shell(*chassis_);
    world_.addRigidBody(chassis_.get(), kChassisGroup,
                        kFloorGroup | kSceneryGroup | (swarm ? kShellGroups : 0));
    for (int k = 0; k < 2; ++k) {
      wheel_[k] = make_body(model.wheel[k], *model.wheel_shape[k], X_WB, kTyreFriction);
      wheel_[k]->setUserIndex3(part_key(index, 1 + k));
      wheel_[k]->setUserIndex(model.wheel_axle_axis[k]);
      wheel_[k]->setUserIndex2(kTyreTag);
      wheel_[k]->setCollisionFlags(wheel_[k]->getCollisionFlags() |
                                   btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
      world_.addRigidBody(wheel_[k].get(), kWheelGroup, kFloorGroup);
      const btVector3 axle(0, 1, 0);
      hinge_[k] = std::make_unique<btHingeConstraint>(
          *chassis_, *wheel_[k], model.chassis.X_B.inverse() * model.pivot_B[k],
          model.wheel[k].X_B.inverse() * model.pivot_B[k],
          model.chassis.X_B.getBasis().transpose() * axle,
          model.wheel[k].X_B.getBasis().transpose() * axle);
      hinge_[k]->setUserConstraintId(part_key(index, 1 + k));
      world_.addConstraint(hinge_[k].get(), true);
      stepper_[k].last_angle = -hinge_[k]->getHingeAngle();
    }
  }

  ~RobotBodies() {
    for (auto& h : hinge_) world_.removeConstraint(h.get());
    for (auto& w : wheel_) world_.removeRigidBody(w.get());
    world_.removeRigidBody(chassis_.get());
  }
  RobotBodies(const RobotBodies&) = delete;
  RobotBodies& operator=(const RobotBodies&) = delete;

  /// Drives the wheels at (left, right) rad/s relative to the body for the next physics step.
  /// The motors are steppers: each wheel's angle follows the integral of its speed (the step
  /// count), the hinge motor's target speed being the commanded speed plus the correction of a
  /// fraction kStepperGain of the angle error per step, within the torque limit. An error beyond
  /// kStepperSlipRad (the load overcame the motor) is forgotten: the stepper skips steps.
  void drive(double left_rad_s, double right_rad_s) {
    const double h = model_.physics_step_s;
    const double impulse = kWheelTorqueLimitNm * h;
    const double speed[2] = {left_rad_s, right_rad_s};
    for (int k = 0; k < 2; ++k) {
      Stepper& s = stepper_[k];
      // Bullet's hinge angle is the chassis' angle relative to the wheel: the wheel's is its
      // negative (and so is the motor's target, below).
      const double angle = -hinge_[k]->getHingeAngle();
      s.turned += std::remainder(angle - s.last_angle, 2.0 * M_PI);
      s.last_angle = angle;
      s.reference += speed[k] * h;
      s.reference = std::clamp(s.reference, s.turned - kStepperSlipRad, s.turned + kStepperSlipRad);
      const double target = speed[k] + kStepperGain * (s.reference - s.turned) / h;
      hinge_[k]->enableAngularMotor(true, -target, impulse);
    }
  }

  /// Sets the robot rolling on the floor at speed v (m/s, along its heading) and turn rate w
  /// (rad/s), its wheels spinning at (left, right) rad/s relative to the body: every part
  /// moves with the body's planar velocity, and each wheel spins about its axle besides.
  void set_motion(double v_mps, double w_rad_s, double left_rad_s, double right_rad_s) {
    const btTransform X_WB = body_pose();
    btVector3 forward = X_WB.getBasis() * btVector3(1, 0, 0);
    forward.setZ(0);
    forward.normalize();
    const btVector3 omega(0, 0, w_rad_s);
    const btVector3 origin = X_WB.getOrigin();
    const auto velocity_at = [&](const btVector3& p) {
      return forward * v_mps + omega.cross(p - origin);
    };
    chassis_->setLinearVelocity(velocity_at(chassis_->getCenterOfMassPosition()));
    chassis_->setAngularVelocity(omega);
    const btVector3 axle = X_WB.getBasis() * btVector3(0, 1, 0);  // rolling forward: about +y
    const double spin[2] = {left_rad_s, right_rad_s};
    for (int k = 0; k < 2; ++k) {
      wheel_[k]->setLinearVelocity(velocity_at(wheel_[k]->getCenterOfMassPosition()));
      wheel_[k]->setAngularVelocity(omega + axle * spin[k]);
    }
  }

  /// X_WB, the robot frame's pose now.
  btTransform body_pose() const {
    return chassis_->getCenterOfMassTransform() * model_.chassis.X_B.inverse();
  }

 private:
  btDiscreteDynamicsWorld& world_;
  const RigidBodySimulator::Model& model_;
  std::unique_ptr<btRigidBody> chassis_;
  std::array<std::unique_ptr<btRigidBody>, 2> wheel_;
  std::array<std::unique_ptr<btHingeConstraint>, 2> hinge_;
  struct Stepper {
    double last_angle = 0.0;  // hinge angle at the last step (rad, in (-pi, pi])
    double turned = 0.0;      // how far the wheel has turned relative to the chassis
    double reference = 0.0;   // how far the steps say it should have
  };
  std::array<Stepper, 2> stepper_{};
};

/// One rollout's Bullet world: built from the immutable model, owned by the rollout alone. The
/// floor, walls and obstacles first, then the simulated robots in index order, then the
/// replayed robots in theirs.
///
/// Order: a swarm's solver visits contacts and constraints in the order of the bodies' keys,
/// robot by robot in index order (ReservedSolver). Where robots touch, a Gauss-Seidel solver's
/// result depends on that order (at the solver's tolerance: measured, two robots pushing each
/// other for 3 s end 1.5 um apart between the two orders), so robots in contact have bits that
/// depend on their indices, and never on anything else; a robot that touches no other has the
/// same bits whatever the others and their order. The same start, index for index, gives the
/// same bits whatever the thread, the memory or the rollout.
class RolloutWorld {
 public:
  /// The scenery, with room for `bodies` robots' contacts; `swarm`: robots meet one another.
  RolloutWorld(const RigidBodySimulator::Model& model, const Scenery::Impl& scenery, int bodies,
               bool swarm)
      : config_(construction_info(bodies)),
        dispatcher_(&config_, bodies),
        solver_(bodies, swarm),
        world_(&dispatcher_, &broadphase_, &solver_, &config_),
        model_(model),
        swarm_(swarm) {
    world_.setGravity(btVector3(0, 0, -kGravityMps2));
    world_.setForceUpdateAllAabbs(false);  // only the robots' parts move
    // The robots are one island: solve it whole, without Bullet's per-step island lists.
    world_.getSimulationIslandManager()->setSplitIslands(false);
    btContactSolverInfo& info = world_.getSolverInfo();
    info.m_splitImpulse = 1;
    info.m_splitImpulsePenetrationThreshold = -0.0001;  // Bullet's -4 cm default is robot-sized
    // Two friction directions per contact; the tyres' are theirs (contact_friction).
    info.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_SIMD | SOLVER_USE_2_FRICTION_DIRECTIONS |
                        SOLVER_ENABLE_FRICTION_DIRECTION_CACHING;
    info.m_numIterations = model.solver_iterations;
    add_static(scenery.floor, btTransform(btQuaternion(0, 0, 0, 1)), kFloorGroup, kFloorFriction);
    for (const SceneryObject& o : scenery.walls)
      add_static(o.contact_shape(), o.contact_pose(), kSceneryGroup, kSceneryFriction);
    for (const SceneryObject& o : scenery.obstacles)
      add_static(o.contact_shape(), o.contact_pose(), kSceneryGroup, kSceneryFriction);
  }

  ~RolloutWorld() {
    for (auto& r : replayed_) world_.removeRigidBody(r.get());
    replayed_.clear();
    robots_.clear();
    for (auto& o : statics_) world_.removeCollisionObject(o.get());
  }
  RolloutWorld(const RolloutWorld&) = delete;
  RolloutWorld& operator=(const RolloutWorld&) = delete;

  /// Adds the next simulated robot, its robot frame at X_WB.
  RobotBodies& add_robot(const btTransform& X_WB) {
    robots_.push_back(std::make_unique<RobotBodies>(world_, model_, X_WB, swarm_,
                                                    static_cast<int>(robots_.size())));
    return *robots_.back();
  }
  RobotBodies& robot(std::size_t j) { return *robots_[j]; }

  /// Adds the next replayed robot: the chassis hull, kinematic (moved, not pushed: its motion
  /// pushes the others), its robot frame at X_WB.
  void add_replayed(const btTransform& X_WB) {
    BodyFrame frame = model_.chassis;
    frame.mass_kg = 0.0;
    frame.principal_moments = btVector3(0, 0, 0);
    auto body = make_body(frame, *model_.chassis_shape, X_WB, kBodyFriction);
    body->setCollisionFlags((body->getCollisionFlags() & ~btCollisionObject::CF_STATIC_OBJECT) |
                            btCollisionObject::CF_KINEMATIC_OBJECT);
    mark_shell(*body);
    body->setUserIndex3(part_key(static_cast<int>(robots_.size() + replayed_.size()), 0));
    world_.addRigidBody(body.get(), kReplayedGroup, kChassisGroup);
    replayed_.push_back(std::move(body));
  }
  /// Puts replayed robot `i`'s robot frame at X_WB for the next step (Bullet gives it the
  /// velocity of that move over the step).
  void move_replayed(std::size_t i, const btTransform& X_WB) {
    replayed_[i]->setWorldTransform(X_WB * model_.chassis.X_B);
  }

  /// One physics step of h, the robots driven as last told (RobotBodies::drive).
  void step() {
    const double h = model_.physics_step_s;
    // The solver starts cold (no impulses carried over from a previous step): the first steps
    // iterate longer, so that contacts and hinges carry the robot's weight at once instead of
    // letting the chassis sag and rock for a fifth of a second.
    world_.getSolverInfo().m_numIterations =
        steps_ < kWarmupSteps ? std::max(kWarmupIterations, model_.solver_iterations)
                              : model_.solver_iterations;
    ++steps_;
    world_.stepSimulation(h, 0, h);
  }

 private:
  /// Pools for `bodies` robots' few contacts each (Bullet's default is 4096 manifolds).
  static btDefaultCollisionConstructionInfo construction_info(int bodies) {
    btDefaultCollisionConstructionInfo info;
    info.m_defaultMaxPersistentManifoldPoolSize = 64 * bodies;
    info.m_defaultMaxCollisionAlgorithmPoolSize = 128 * bodies;
    return info;
  }

  void add_static(const btCollisionShape& shape, const btTransform& pose, int group,
                  double friction) {
    auto o = std::make_unique<btCollisionObject>();
    // Bullet takes a non-const shape but only reads a static object's shape.
    o->setCollisionShape(const_cast<btCollisionShape*>(&shape));
    o->setWorldTransform(pose);
    o->setFriction(friction);
    o->setRestitution(0.0);
    o->setCollisionFlags(o->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
    // Never active: with setForceUpdateAllAabbs(false) its bounding box is not recomputed and
    // re-inserted into the broadphase every step.
    o->setActivationState(FIXED_BASE_MULTI_BODY);
    o->setUserIndex3(static_cast<int>(statics_.size()));
    world_.addCollisionObject(o.get(), group, kRobotGroups);
    statics_.push_back(std::move(o));
  }

  btDefaultCollisionConfiguration config_;
  ReservedDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  ReservedSolver solver_;
  btDiscreteDynamicsWorld world_;
  const RigidBodySimulator::Model& model_;
  bool swarm_;
  std::vector<std::unique_ptr<btCollisionObject>> statics_;
  std::vector<std::unique_ptr<RobotBodies>> robots_;
  std::vector<std::unique_ptr<btRigidBody>> replayed_;
  int steps_ = 0;  // physics steps taken
};

/// The planar pose of B: its axle point's horizontal position, its x axis' heading.
Pose2 planar_pose(const btTransform& X_WB, double axle_height_m) {
  const btVector3 axle = X_WB * btVector3(0, 0, axle_height_m);
  const btVector3 forward = X_WB.getBasis().getColumn(0);
  return {axle.x(), axle.y(), std::atan2(forward.y(), forward.x())};
}

/// A replayed robot's pose a fraction `f` (0 .. 1) through control step `k`: from poses[k]
/// towards poses[k + 1] (held past the last), the heading the short way round.
Pose2 replayed_pose(const ReplayedRobot& r, std::int64_t k, double f) {
  const std::size_t last = r.poses.size() - 1;
  const Pose2& a = r.poses[std::min<std::size_t>(static_cast<std::size_t>(k), last)];
  const Pose2& b = r.poses[std::min<std::size_t>(static_cast<std::size_t>(k) + 1, last)];
  return {a.x_m + f * (b.x_m - a.x_m), a.y_m + f * (b.y_m - a.y_m),
          a.theta_rad + f * std::remainder(b.theta_rad - a.theta_rad, 2.0 * M_PI)};
}

/// One simulated robot's rollout state besides its bodies: its controller, its noise streams
/// (rollout stream `stream` as a robot alone draws them), its motors, its sensors' refresh and
/// its faults.
struct RobotRun {
  RobotRun(const Scene& scene, const ProcessNoise& noise, const FaultSchedule& schedule,
           const StartPose& from, std::uint64_t seed, std::uint64_t stream, double physics_step_s)
      : controller(scene.controller->start()),
        draw(draw_rollout(from, noise, seed, stream)),
        ir_gains(noise.ir_gain_sd > 0.0 ? &draw.ir_gain : nullptr),
        rng(seed, stream),
        motor(scene.calibration.motor, scene.fidelity.wheel_noise, physics_step_s),
        drift(draw, noise, seed, stream),
        left_gain(draw.left_gain),
        right_gain(draw.right_gain),
        refresh(scene.fidelity.sensor_refresh_hz),
        faults(schedule, from.t0_s),
        fault_rng(seed, stream + kFaultStreamOffset),
        pose(draw.start),
        moving(from.moving) {
    motor.set_gains(draw.left_gain, draw.right_gain);
  }
  RobotRun(const RobotRun&) = delete;  // ir_gains points into draw
  RobotRun& operator=(const RobotRun&) = delete;

  std::unique_ptr<ControllerRun> controller;
  RolloutDraw draw;
  const std::array<double, kIrSensorCount>* ir_gains;  // &draw.ir_gain, or none
  Rng rng;
  MotorResponse motor;
  WheelGainDrift drift;
  double left_gain, right_gain;
  ProximityReadings ir{};
  SensorRefresh refresh;
  FaultTimeline faults;
  Rng fault_rng;
  Pose2 pose;  // now: the drawn start, then after each control step
  bool moving;
  WheelCommand command{};
};

/// Control step `k` of robot `r` (its bodies `bodies`): its sensors read (when they refresh)
/// through `sensors`, its faults, its wheel gains' drift, its controller's command; at k = 0 a
/// moving start sets its bodies rolling.
void control_step(RobotRun& r, RobotBodies& bodies, const IrSensors& sensors, const Scene& scene,
                  std::int64_t k, const ShellCircles* shells) {
  const FaultEffect& effect = r.faults.at(k);
  r.refresh.at_step(k, effect, r.fault_rng, r.ir, [&](ProximityReadings& readings) {
    sensors.read(to_rigid(bodies.body_pose()), r.rng, readings, r.ir_gains, shells);
  });
  if (r.drift.advance(k, r.left_gain, r.right_gain)) r.motor.set_gains(r.left_gain, r.right_gain);
  r.command = r.motor.set_faulty_command(
      effect, r.controller->step(r.ir, double(k) * kControlPeriodS), r.rng);
  if (k == 0 && r.moving) {
    r.motor.settle();
    const WheelGeometry g = effective_wheels(scene.robot, scene.calibration);
    const double left = g.left_radius_m * r.motor.left_rad_s();
    const double right = g.right_radius_m * r.motor.right_rad_s();
    bodies.set_motion(0.5 * (left + right), (right - left) / g.separation_m, r.motor.left_rad_s(),
                      r.motor.right_rad_s());
  }
}

}  // namespace

RigidBodySimulator::RigidBodySimulator(const Scene& scene)
    : RigidBodySimulator(std::make_shared<const Scene>(scene)) {}

RigidBodySimulator::RigidBodySimulator(std::shared_ptr<const Scene> shared_scene)
    : scene_(std::move(shared_scene)),
      noise_(scene_->calibration.spread.process_for(scene_->fidelity.preset)),
      every_robot_faults_(scene_->faults.of_robot(kEveryRobot)) {
  const Scene& scene = *scene_;
  for (const Fault& f : scene.faults.list)
    if (f.robot != kEveryRobot && robot_faults_.count(f.robot) == 0)
      robot_faults_.emplace(f.robot, FaultSchedule(scene.faults.of_robot(f.robot)));
  const Fidelity& f = scene.fidelity;
  require_dynamics(f, Dynamics::rigid_body);
  require_ray_calibration(scene);
  const RobotModel& robot = scene.robot;
  require_mass(robot.source, "body", robot.body_inertia);
  require_mass(robot.source, "left wheel", robot.wheel_inertia[0]);
  require_mass(robot.source, "right wheel", robot.wheel_inertia[1]);

  auto model = std::make_unique<Model>();
  model->axle_height_m = robot.wheel_axle_height_m;
  model->chassis = principal_frame(robot.body_inertia);
  model->chassis_shape = chassis_hull(robot, model->chassis);
  // The wheels: the calibrated effective radii and separation when there are some. The robot
  // stands higher or lower by their mean radius, and the axle leans by their difference.
  const WheelGeometry g = effective_wheels(robot, scene.calibration);
  const double radius[2] = {g.left_radius_m, g.right_radius_m};
  const double y_mid = (robot.wheel_inertia[0].com_m[1] + robot.wheel_inertia[1].com_m[1]) / 2;
  model->lift_m = (radius[0] + radius[1]) / 2 - robot.wheel_radius_m;
  for (int k = 0; k < 2; ++k) {
    RigidInertia in = robot.wheel_inertia[k];
    in.com_m[1] = y_mid + (k == 0 ? 0.5 : -0.5) * g.separation_m;
    in.com_m[2] += (radius[k] - radius[1 - k]) / 2;  // unequal wheels: the axle leans
    model->wheel[k] = principal_frame(in);
    model->wheel_shape[k] = wheel_tyre(robot.source, model->wheel[k], radius[k]);
    model->pivot_B[k] = model->wheel[k].X_B.getOrigin();
    model->wheel_axle_axis[k] =
        (model->wheel[k].X_B.getBasis().transpose() * btVector3(0, 1, 0)).closestAxis();
  }
  model->rest_pitch_rad =
      rest_pitch(robot, model->chassis, *model->chassis_shape, model->axle_height_m, model->lift_m);
  model->steps_per_control = steps_per_control_period(f);
  model->substeps = f.substeps;
  model->solver_iterations = f.solver_iterations;
  model->physics_step_s = f.dt_s / f.substeps;
  model_ = std::move(model);
  // Bullet's contact callback is one global; every rigid-body simulator sets the same function,
  // once, before any rollout runs.
  static std::once_flag callback_set;
  std::call_once(callback_set, [] { gContactAddedCallback = contact_friction; });

  scenery_ = std::make_shared<Scenery>(
      scene.arena, f.sensor == SensorModel::ray ? &scene.calibration.ir_ray : nullptr,
      scene.calibration.source, ray_origins(robot, Dynamics::rigid_body));
  sensors_ = std::make_unique<IrSensors>(scene, scenery_);
}

RigidBodySimulator::~RigidBodySimulator() = default;

double RigidBodySimulator::rest_pitch_rad() const { return model_->rest_pitch_rad; }

void RigidBodySimulator::check_start(const Pose2& pose) const {
  if (!std::isfinite(pose.x_m) || !std::isfinite(pose.y_m) || !std::isfinite(pose.theta_rad))
    throw InputError("start pose is not finite");
  const Arena& arena = scene_->arena;
  const auto refuse = [&](const std::string& why) {
    std::ostringstream s;
    s << "start pose (" << pose.x_m << ", " << pose.y_m << ") m is outside the arena: " << why;
    throw InputError(s.str());
  };
  const double r = scene_->robot.body_radius_m, h = scene_->robot.body_height_m;
  for (const WallPanel& p : arena.panels)
    if (horizontal_distance_m(p.mesh, pose.x_m, pose.y_m, 0.0, h) < r)
      refuse("the robot's body would overlap the wall '" + p.surface + "'");
  for (const Obstacle& o : arena.obstacles)
    if (horizontal_distance_m(o.mesh, pose.x_m, pose.y_m, 0.0, h) < r)
      refuse("the robot's body would overlap obstacle '" + o.name + "'");
  const double far = 1e3;
  for (int k = 0; k < 16; ++k) {
    const double a = 2.0 * M_PI * k / 16;
    if (!scenery_
             ->cast({pose.x_m, pose.y_m, arena.wall_height_m / 2}, {std::cos(a), std::sin(a), 0.0},
                    far, true)
             .hit)
      refuse("no wall encloses it");
  }
}

Pose2 RigidBodySimulator::rollout(const StartPose& from, std::int64_t control_steps,
                                  std::uint64_t seed, std::uint64_t stream,
                                  std::vector<TraceRow>* trace) const {
  const SwarmStart alone{{from}, {}};
  Pose2 end;
  simulate(alone, control_steps, seed, stream, &end, trace != nullptr ? &trace : nullptr);
  return end;
}

void RigidBodySimulator::swarm_rollout(const SwarmStart& start, std::int64_t control_steps,
                                       std::uint64_t seed, std::uint64_t stream, Pose2* out,
                                       std::vector<std::vector<TraceRow>>* traces) const {
  if (start.robots.empty()) throw InputError("a swarm needs at least one robot");
  std::vector<std::vector<TraceRow>*> rows;
  if (traces != nullptr) {
    traces->assign(start.robots.size(), {});
    for (auto& t : *traces) rows.push_back(&t);
  }
  simulate(start, control_steps, seed, stream, out, traces != nullptr ? rows.data() : nullptr);
}

void RigidBodySimulator::check_swarm_start(const SwarmStart& start) const {
  require_swarm_layout(*this, start, scene_->robot.body_radius_m);
  if (start.robots.size() > 1 || !start.replayed.empty())
    shell_reflectance(scene_->calibration, scene_->fidelity.sensor);
}

const FaultSchedule& RigidBodySimulator::faults_of(std::size_t robot) const {
  const auto named = robot_faults_.find(static_cast<int>(robot));
  return named != robot_faults_.end() ? named->second : every_robot_faults_;
}

// The control steps of every robot together: all read their sensors at the step's start (the
// others' shells where they are then), set their commands, then the world takes the step's
// physics steps, each with every robot's motors and the replayed robots' moves. Robots are
// visited in index order throughout (see RolloutWorld on Bullet's order).
void RigidBodySimulator::simulate(const SwarmStart& start, std::int64_t control_steps,
                                  std::uint64_t seed, std::uint64_t stream, Pose2* out,
                                  std::vector<TraceRow>* const* traces) const {
  const Model& m = *model_;
  const std::size_t robots = start.robots.size(), replayed = start.replayed.size();
  const bool swarm = robots > 1 || replayed > 0;
  std::vector<std::unique_ptr<RobotRun>> runs;
  for (std::size_t j = 0; j < robots; ++j)
    runs.push_back(std::make_unique<RobotRun>(*scene_, noise_, faults_of(j), start.robots[j], seed,
                                              stream + std::uint64_t(j) * kRobotStreamStride,
                                              m.physics_step_s));
  RolloutWorld world(m, scenery_->impl(), static_cast<int>(robots + replayed), swarm);
  const auto X_WB = [&](const Pose2& pose) {
    return body_pose(pose, m.lift_m, m.rest_pitch_rad, m.axle_height_m);
  };
  for (const auto& r : runs) world.add_robot(X_WB(r->pose));
  for (const ReplayedRobot& r : start.replayed) world.add_replayed(X_WB(r.poses.front()));
  // A swarm's sensors see the others' shells where they are at the step's start; a robot
  // alone's see the scenery only.
  const double rho = swarm ? shell_reflectance(scene_->calibration, scene_->fidelity.sensor) : 1.0;
  std::vector<double> shell_x(robots + replayed), shell_y(robots + replayed);
  std::vector<double> view_x(robots + replayed), view_y(robots + replayed);
  const int physics_steps = m.steps_per_control * m.substeps;
  for (std::int64_t k = 0; k < control_steps; ++k) {
    for (std::size_t j = 0; j < robots; ++j) {
      shell_x[j] = runs[j]->pose.x_m;
      shell_y[j] = runs[j]->pose.y_m;
    }
    for (std::size_t i = 0; i < replayed; ++i) {
      const Pose2 p = replayed_pose(start.replayed[i], k, 0.0);
      shell_x[robots + i] = p.x_m;
      shell_y[robots + i] = p.y_m;
    }
    for (std::size_t j = 0; j < robots; ++j) {
      // Robot j's view: the others' shells in index order, its own left out.
      std::size_t n = 0;
      for (std::size_t c = 0; c < robots + replayed; ++c) {
        if (c == j) continue;
        view_x[n] = shell_x[c];
        view_y[n] = shell_y[c];
        ++n;
      }
      const ShellCircles others{view_x.data(), view_y.data(), static_cast<int>(n),
                                scene_->robot.body_height_m, rho};
      control_step(*runs[j], world.robot(j), *sensors_, *scene_, k, swarm ? &others : nullptr);
    }
    for (int p = 0; p < physics_steps; ++p) {
      for (std::size_t j = 0; j < robots; ++j) {
        MotorResponse& motor = runs[j]->motor;
        motor.advance();
        world.robot(j).drive(motor.left_rad_s(), motor.right_rad_s());
      }
      for (std::size_t i = 0; i < replayed; ++i)
        world.move_replayed(
            i, X_WB(replayed_pose(start.replayed[i], k, double(p + 1) / double(physics_steps))));
      world.step();
    }
    for (std::size_t j = 0; j < robots; ++j) {
      RobotRun& r = *runs[j];
      r.pose = planar_pose(world.robot(j).body_pose(), m.axle_height_m);
      if (traces != nullptr && traces[j] != nullptr)
        traces[j]->push_back({k + 1, r.pose, r.ir, r.command});
    }
  }
  for (std::size_t j = 0; j < robots; ++j) out[j] = runs[j]->pose;
}

}  // namespace foresight
