#include "sim/bullet/rigid_body_simulator.hpp"

#include <BulletCollision/CollisionDispatch/btSimulationIslandManager.h>
#include <LinearMath/btConvexHullComputer.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <sstream>

#include "foresight/core/error.hpp"
#include "foresight/core/rng.hpp"
#include "foresight/rollout/rollout_draw.hpp"
#include "rollout/arena_geometry.hpp"
#include "rollout/ir_sensors.hpp"
#include "rollout/planar_motion.hpp"
#include "sim/bullet/scenery_impl.hpp"

namespace foresight {
namespace {

// Collision groups: the robot's parts meet the floor and the scenery, not each other.
constexpr int kSceneryGroup = 1 << 6;
constexpr int kFloorGroup = 1 << 7;
constexpr int kChassisGroup = 1 << 8;
constexpr int kWheelGroup = 1 << 9;
constexpr int kRobotGroups = kChassisGroup | kWheelGroup;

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

/// Bullet's contact-added callback: a tyre's friction acts along its rolling direction and its
/// axle, not along directions fixed in the world. (Sequential impulses converge slowly on a
/// light wheel between a heavy body and the floor when its two friction rows are coupled, and at
/// 10 iterations a robot heading 45 degrees from the world axes then starts to spin.) It only
/// writes the contact point it is given.
bool align_tyre_friction(btManifoldPoint& cp, const btCollisionObjectWrapper* a, int, int,
                         const btCollisionObjectWrapper* b, int, int) {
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

/// Room for the contacts, manifolds and constraint rows of one robot among walls and obstacles,
/// reserved when a rollout's world is built: Bullet grows these arrays when a step needs more
/// than any step before it did, and steps must not allocate.
constexpr int kReservedManifolds = 64;
constexpr int kReservedContactRows = 256;

/// Bullet's collision dispatcher with its manifold list reserved.
class ReservedDispatcher final : public btCollisionDispatcher {
 public:
  explicit ReservedDispatcher(btCollisionConfiguration* config) : btCollisionDispatcher(config) {
    m_manifoldsPtr.reserve(kReservedManifolds);
  }
};

/// Bullet's sequential-impulse solver with its work arrays reserved.
class ReservedSolver final : public btSequentialImpulseConstraintSolver {
 public:
  ReservedSolver() {
    m_tmpSolverBodyPool.reserve(16);
    m_tmpSolverContactConstraintPool.reserve(kReservedContactRows);
    m_tmpSolverNonContactConstraintPool.reserve(kReservedContactRows);
    m_tmpSolverContactFrictionConstraintPool.reserve(2 * kReservedContactRows);
    m_tmpSolverContactRollingFrictionConstraintPool.reserve(kReservedContactRows);
    m_orderTmpConstraintPool.reserve(kReservedContactRows);
    m_orderNonContactConstraintPool.reserve(kReservedContactRows);
    m_orderFrictionConstraintPool.reserve(2 * kReservedContactRows);
    m_tmpConstraintSizesPool.reserve(16);
  }
};

/// One rollout's Bullet world: built from the immutable model, owned by the rollout alone.
class RolloutWorld {
 public:
  RolloutWorld(const RigidBodySimulator::Model& model, const Scenery::Impl& scenery,
               const btTransform& X_WB)
      : config_(construction_info()),
        dispatcher_(&config_),
        world_(&dispatcher_, &broadphase_, &solver_, &config_),
        model_(model) {
    world_.setGravity(btVector3(0, 0, -kGravityMps2));
    world_.setForceUpdateAllAabbs(false);  // only the robot's parts move
    // The robot is one island: solve it whole, without Bullet's per-step island lists.
    world_.getSimulationIslandManager()->setSplitIslands(false);
    btContactSolverInfo& info = world_.getSolverInfo();
    info.m_splitImpulse = 1;
    info.m_splitImpulsePenetrationThreshold = -0.0001;  // Bullet's -4 cm default is robot-sized
    // Two friction directions per contact; the tyres' are theirs (align_tyre_friction).
    info.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_SIMD | SOLVER_USE_2_FRICTION_DIRECTIONS |
                        SOLVER_ENABLE_FRICTION_DIRECTION_CACHING;
    info.m_numIterations = model.solver_iterations;
    add_static(scenery.floor, btTransform(btQuaternion(0, 0, 0, 1)), kFloorGroup, kFloorFriction);
    for (const SceneryObject& o : scenery.walls)
      add_static(o.contact_shape(), o.contact_pose(), kSceneryGroup, kSceneryFriction);
    for (const SceneryObject& o : scenery.obstacles)
      add_static(o.contact_shape(), o.contact_pose(), kSceneryGroup, kSceneryFriction);
    chassis_ = add_body(model.chassis, *model.chassis_shape, X_WB, kChassisGroup, kBodyFriction);
    for (int k = 0; k < 2; ++k) {
      wheel_[k] = add_body(model.wheel[k], *model.wheel_shape[k], X_WB, kWheelGroup, kTyreFriction,
                           kFloorGroup);
      wheel_[k]->setUserIndex(model.wheel_axle_axis[k]);
      wheel_[k]->setUserIndex2(kTyreTag);
      wheel_[k]->setCollisionFlags(wheel_[k]->getCollisionFlags() |
                                   btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
      const btVector3 axle(0, 1, 0);
      hinge_[k] = std::make_unique<btHingeConstraint>(
          *chassis_, *wheel_[k], model.chassis.X_B.inverse() * model.pivot_B[k],
          model.wheel[k].X_B.inverse() * model.pivot_B[k],
          model.chassis.X_B.getBasis().transpose() * axle,
          model.wheel[k].X_B.getBasis().transpose() * axle);
      world_.addConstraint(hinge_[k].get(), true);
      stepper_[k].last_angle = -hinge_[k]->getHingeAngle();
    }
  }

  ~RolloutWorld() {
    for (auto& h : hinge_) world_.removeConstraint(h.get());
    for (auto& w : wheel_) world_.removeRigidBody(w.get());
    world_.removeRigidBody(chassis_.get());
    for (auto& o : statics_) world_.removeCollisionObject(o.get());
  }
  RolloutWorld(const RolloutWorld&) = delete;
  RolloutWorld& operator=(const RolloutWorld&) = delete;

  /// One physics step of h with the wheels driven at (left, right) rad/s relative to the body.
  /// The motors are steppers: each wheel's angle follows the integral of its speed (the step
  /// count), the hinge motor's target speed being the commanded speed plus the correction of a
  /// fraction kStepperGain of the angle error per step, within the torque limit. An error beyond
  /// kStepperSlipRad (the load overcame the motor) is forgotten: the stepper skips steps.
  void step(double left_rad_s, double right_rad_s) {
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
    // The solver starts cold (no impulses carried over from a previous step): the first steps
    // iterate longer, so that contacts and hinges carry the robot's weight at once instead of
    // letting the chassis sag and rock for a fifth of a second.
    world_.getSolverInfo().m_numIterations =
        steps_ < kWarmupSteps ? std::max(kWarmupIterations, model_.solver_iterations)
                              : model_.solver_iterations;
    ++steps_;
    world_.stepSimulation(h, 0, h);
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
  static btDefaultCollisionConstructionInfo construction_info() {
    btDefaultCollisionConstructionInfo info;
    info.m_defaultMaxPersistentManifoldPoolSize = 64;  // a robot's few contacts, not 4096
    info.m_defaultMaxCollisionAlgorithmPoolSize = 128;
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
    world_.addCollisionObject(o.get(), group, kRobotGroups);
    statics_.push_back(std::move(o));
  }

  std::unique_ptr<btRigidBody> add_body(const BodyFrame& frame, const btCollisionShape& shape,
                                        const btTransform& X_WB, int group, double friction,
                                        int collides_with = kFloorGroup | kSceneryGroup) {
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
    world_.addRigidBody(body.get(), group, collides_with);
    return body;
  }

  btDefaultCollisionConfiguration config_;
  ReservedDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  ReservedSolver solver_;
  btDiscreteDynamicsWorld world_;
  const RigidBodySimulator::Model& model_;
  std::vector<std::unique_ptr<btCollisionObject>> statics_;
  std::unique_ptr<btRigidBody> chassis_;
  std::array<std::unique_ptr<btRigidBody>, 2> wheel_;
  std::array<std::unique_ptr<btHingeConstraint>, 2> hinge_;
  struct Stepper {
    double last_angle = 0.0;  // hinge angle at the last step (rad, in (-pi, pi])
    double turned = 0.0;      // how far the wheel has turned relative to the chassis
    double reference = 0.0;   // how far the steps say it should have
  };
  std::array<Stepper, 2> stepper_{};
  int steps_ = 0;  // physics steps taken
};

/// The planar pose of B: its axle point's horizontal position, its x axis' heading.
Pose2 planar_pose(const btTransform& X_WB, double axle_height_m) {
  const btVector3 axle = X_WB * btVector3(0, 0, axle_height_m);
  const btVector3 forward = X_WB.getBasis().getColumn(0);
  return {axle.x(), axle.y(), std::atan2(forward.y(), forward.x())};
}

}  // namespace

RigidBodySimulator::RigidBodySimulator(const Scene& scene)
    : RigidBodySimulator(std::make_shared<const Scene>(scene)) {}

RigidBodySimulator::RigidBodySimulator(std::shared_ptr<const Scene> shared_scene)
    : scene_(std::move(shared_scene)),
      noise_(scene_->calibration.spread.process_for(scene_->fidelity.preset)),
      faults_(scene_->faults) {
  const Scene& scene = *scene_;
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
  std::call_once(callback_set, [] { gContactAddedCallback = align_tyre_friction; });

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
  const Model& m = *model_;
  const std::unique_ptr<ControllerRun> controller = scene_->controller->start();
  const double refresh_hz = scene_->fidelity.sensor_refresh_hz;
  const RolloutDraw draw = draw_rollout(from, noise_, seed, stream);
  const Pose2& start = draw.start;
  const std::array<double, kIrSensorCount>* ir_gains =
      noise_.ir_gain_sd > 0.0 ? &draw.ir_gain : nullptr;
  Rng rng(seed, stream);
  MotorResponse motor(scene_->calibration.motor, scene_->fidelity.wheel_noise, m.physics_step_s);
  motor.set_gains(draw.left_gain, draw.right_gain);
  WheelGainDrift drift(draw, noise_, seed, stream);
  double left_gain = draw.left_gain, right_gain = draw.right_gain;
  RolloutWorld world(m, scenery_->impl(),
                     body_pose(start, m.lift_m, m.rest_pitch_rad, m.axle_height_m));
  const int physics_steps = m.steps_per_control * m.substeps;
  ProximityReadings ir{};
  SensorRefresh refresh(refresh_hz);
  Pose2 pose = start;
  FaultTimeline faults(faults_, from.t0_s);
  Rng fault_rng(seed, stream + kFaultStreamOffset);
  for (std::int64_t k = 0; k < control_steps; ++k) {
    const FaultEffect& effect = faults.at(k);
    refresh.at_step(k, effect, fault_rng, ir, [&](ProximityReadings& out) {
      sensors_->read(to_rigid(world.body_pose()), rng, out, ir_gains);
    });
    if (drift.advance(k, left_gain, right_gain)) motor.set_gains(left_gain, right_gain);
    const WheelCommand cmd =
        motor.set_faulty_command(effect, controller->step(ir, double(k) * kControlPeriodS), rng);
    if (k == 0 && from.moving) {
      motor.settle();
      const WheelGeometry g = effective_wheels(scene_->robot, scene_->calibration);
      const double left = g.left_radius_m * motor.left_rad_s();
      const double right = g.right_radius_m * motor.right_rad_s();
      world.set_motion(0.5 * (left + right), (right - left) / g.separation_m, motor.left_rad_s(),
                       motor.right_rad_s());
    }
    for (int j = 0; j < physics_steps; ++j) {
      motor.advance();
      world.step(motor.left_rad_s(), motor.right_rad_s());
    }
    pose = planar_pose(world.body_pose(), m.axle_height_m);
    if (trace != nullptr) trace->push_back({k + 1, pose, ir, cmd});
  }
  return pose;
}

}  // namespace foresight
