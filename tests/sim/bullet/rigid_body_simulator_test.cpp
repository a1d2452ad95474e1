// The rigid-body fidelity (src/sim/bullet/rigid_body_simulator.hpp): it agrees with the
// kinematic model where both are exact, stays out of walls and obstacles, and is deterministic.
#include "sim/bullet/rigid_body_simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "foresight/core/error.hpp"
#include "foresight/io/shipped_files.hpp"
#include "foresight/predict/predictor.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "rollout/arena_geometry.hpp"
#include "sim/bullet/bullet_test_support.hpp"
#include "sim/kinematic_simulator.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

using test::error_of;

/// The dynamic and the raycast scene, both noise-free (per step and per rollout), driven by a
/// constant command.
struct Pair {
  Scene dynamic, kinematic;
  explicit Pair(WheelCommand command) {
    dynamic = test::scene_with_ray_model("dynamic");
    kinematic = dynamic;
    kinematic.fidelity = fidelity_preset("raycast");
    for (Scene* s : {&dynamic, &kinematic}) {
      s->fidelity.reading_noise = false;
      s->fidelity.wheel_noise = false;
      s->calibration.spread.process.clear();
      s->controller = std::make_shared<test::ConstantController>(command);
    }
  }
};

double distance_m(const Pose2& a, const Pose2& b) {
  return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m);
}

TEST(RigidBody, DrivingStraightMatchesKinematicsWithin1mmOver10s) {
  const Pair pair({200, 200});
  const RigidBodySimulator dynamic(pair.dynamic);
  const KinematicSimulator kinematic(pair.kinematic);
  for (double heading : {0.0, M_PI / 4, 2.0}) {
    const Pose2 start{-0.12 * std::cos(heading), -0.12 * std::sin(heading), heading};
    std::vector<TraceRow> a, b;
    dynamic.rollout(start, 1000, 1, 0, &a);
    kinematic.rollout(start, 1000, 1, 0, &b);
    double worst = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k)
      worst = std::max(worst, distance_m(a[k].pose, b[k].pose));
    EXPECT_LT(worst, 1e-3) << "heading " << heading;
    EXPECT_NEAR(a.back().pose.theta_rad, b.back().pose.theta_rad, 2e-3) << "heading " << heading;
    EXPECT_GT(distance_m(a.back().pose, start), 0.2);  // it drove 10 s at about 26 mm/s
  }
}

TEST(RigidBody, AMovingStartFollowsTheKinematicOneFromTheFirstSteps) {
  // Moving starts (wheels and body already at the first command's speeds), straight and
  // turning: the first half second as the kinematic model's moving start has it.
  for (const WheelCommand command : {WheelCommand{200, 200}, WheelCommand{100, 300}}) {
    const Pair pair(command);
    const RigidBodySimulator dynamic(pair.dynamic);
    const KinematicSimulator kinematic(pair.kinematic);
    StartPose moving{0.0, 0.0, 0.4};
    moving.moving = true;
    std::vector<TraceRow> a, b, rest;
    dynamic.rollout(moving, 50, 1, 0, &a);
    kinematic.rollout(moving, 50, 1, 0, &b);
    kinematic.rollout(moving.pose, 50, 1, 0, &rest);
    // Within the half millimetre by which the two differ from rest starts too (the body
    // settling on its wheels), against 1.2 mm between a moving and a resting start.
    for (std::size_t k : {4u, 19u, 49u}) EXPECT_LT(distance_m(a[k].pose, b[k].pose), 0.5e-3) << k;
    EXPECT_GT(distance_m(rest.back().pose, b.back().pose), 0.8e-3);
  }
}

TEST(RigidBody, TurningFollowsTheKinematicArc) {
  const Pair pair({100, 300});
  const RigidBodySimulator dynamic(pair.dynamic);
  const KinematicSimulator kinematic(pair.kinematic);
  const Pose2 a = dynamic.rollout({0.0, 0.0, 0.3}, 300, 1, 0, nullptr);
  const Pose2 b = kinematic.rollout({0.0, 0.0, 0.3}, 300, 1, 0, nullptr);
  EXPECT_LT(distance_m(a, b), 1e-3);
  EXPECT_NEAR(wrap_angle(a.theta_rad - b.theta_rad), 0.0, 0.01);
  EXPECT_GT(std::abs(wrap_angle(b.theta_rad - 0.3)), 1.0);  // it did turn
}

TEST(RigidBody, StandingStillStaysPut) {
  const Pair pair({0, 0});
  const RigidBodySimulator dynamic(pair.dynamic);
  const Pose2 start{0.1, -0.05, 1.0};
  const Pose2 end = dynamic.rollout(start, 200, 1, 0, nullptr);
  EXPECT_LT(distance_m(start, end), 3e-4);  // it settles onto its contacts
  EXPECT_NEAR(end.theta_rad, start.theta_rad, 1e-3);
  EXPECT_LT(dynamic.rest_pitch_rad(), 0.0);  // the centre of mass is above the axle: it tips back
}

TEST(RigidBody, ARobotDrivenIntoTheWallStaysOutsideIt) {
  const Pair pair({500, 500});
  const RigidBodySimulator dynamic(pair.dynamic);
  const double limit = pair.dynamic.arena.radius_m - pair.dynamic.robot.body_radius_m;
  for (double heading : {0.0, 1.0, 4.0}) {  // one of them into the grey panel (200..260 deg)
    std::vector<TraceRow> trace;
    dynamic.rollout({0.0, 0.0, heading}, 1000, 1, 0, &trace);
    double farthest = 0.0;
    for (const TraceRow& r : trace)
      farthest = std::max(farthest, std::hypot(r.pose.x_m, r.pose.y_m));
    // The body's bottom edge reaches the wall first (the chassis is pitched back): allow its
    // lean, a few tenths of a millimetre at the wall's foot, plus the contact solver's slop.
    EXPECT_LT(farthest, limit + 1e-3) << "heading " << heading;
    EXPECT_GT(farthest, limit - 3e-3) << "heading " << heading;  // it did reach the wall
    const double bearing = std::atan2(trace.back().pose.y_m, trace.back().pose.x_m);
    EXPECT_NEAR(std::remainder(bearing - heading, 2 * M_PI), 0.0, 0.3) << "heading " << heading;
  }
}

TEST(RigidBody, ARobotDrivenIntoAnObstacleStaysOutsideIt) {
  Pair pair({400, 400});
  pair.dynamic.calibration.ir_ray.reflectance["crate"] = 1.0;
  const Obstacle box = test::box_obstacle("crate", "crate", {0.04, 0.2, 0.05}, 0.15, 0.0, 0.0);
  const Obstacle post = test::cylinder_obstacle("post", "crate", 0.02, 0.05, -0.1, 0.15);
  pair.dynamic.arena.obstacles = {box, post};
  const RigidBodySimulator dynamic(pair.dynamic);
  const double r = pair.dynamic.robot.body_radius_m;
  for (const Pose2& start : {Pose2{-0.05, 0.0, 0.0}, Pose2{-0.1, 0.0, M_PI / 2}}) {
    std::vector<TraceRow> trace;
    dynamic.rollout(start, 500, 1, 0, &trace);
    double closest_box = INFINITY, closest_post = INFINITY;
    for (const TraceRow& t : trace) {
      closest_box =
          std::min(closest_box, horizontal_distance_m(box.mesh, t.pose.x_m, t.pose.y_m, 0.0, 0.05));
      closest_post = std::min(closest_post,
                              horizontal_distance_m(post.mesh, t.pose.x_m, t.pose.y_m, 0.0, 0.05));
    }
    const double closest = std::min(closest_box, closest_post);
    EXPECT_GT(closest, r - 1e-3);
    EXPECT_LT(closest, r + 3e-3);  // it reached the obstacle and was stopped there
  }
}

TEST(RigidBody, MeshObstaclesStopTheBodyAndTheRays) {
  Pair pair({300, 300});
  pair.dynamic.arena = load_arena(shipped_path("models/arena/arena_with_obstacles.urdf"));
  const RigidBodySimulator dynamic(pair.dynamic);
  const Obstacle* prism = nullptr;
  for (const Obstacle& o : pair.dynamic.arena.obstacles)
    if (o.shape == ObstacleShape::mesh) prism = &o;
  ASSERT_NE(prism, nullptr);
  const double heading = std::atan2(prism->position_m[1], prism->position_m[0]);  // towards it
  std::vector<TraceRow> trace;
  dynamic.rollout({0.0, 0.0, heading}, 600, 1, 0, &trace);
  double closest = INFINITY;
  int max_front = 0;
  for (const TraceRow& t : trace) {
    closest =
        std::min(closest, horizontal_distance_m(prism->mesh, t.pose.x_m, t.pose.y_m, 0.0, 0.05));
    max_front = std::max({max_front, t.ir[0], t.ir[7]});
  }
  EXPECT_GT(closest, pair.dynamic.robot.body_radius_m - 1e-3);
  EXPECT_LT(closest, pair.dynamic.robot.body_radius_m + 3e-3);
  EXPECT_GT(max_front, 1000);  // its front sensors saw the prism close up
}

TEST(RigidBody, TheUrdfGivesTheMassesAndTheWheels) {
  const RobotModel r = load_robot(shipped_path("models/epuck/epuck.urdf"));
  EXPECT_DOUBLE_EQ(r.body_inertia.mass_kg, 0.15);
  EXPECT_DOUBLE_EQ(r.body_inertia.com_m[2], 0.025);
  EXPECT_DOUBLE_EQ(r.body_inertia.inertia_kg_m2[2][2], 9.2e-5);
  for (int k = 0; k < 2; ++k) {
    EXPECT_DOUBLE_EQ(r.wheel_inertia[k].mass_kg, 0.005);
    EXPECT_NEAR(r.wheel_inertia[k].com_m[1], k == 0 ? 0.0265 : -0.0265, 1e-12);
    EXPECT_NEAR(r.wheel_inertia[k].inertia_kg_m2[1][1], 1.05e-6, 1e-18);  // about the axle
  }
  EXPECT_DOUBLE_EQ(r.wheel_width_m, 0.003);
  EXPECT_DOUBLE_EQ(r.wheel_axle_height_m, 0.0205);
  EXPECT_NEAR(r.mass_kg, 0.16, 1e-12);
}

TEST(RigidBody, SimulatesAWallOfAnyShape) {
  // A square arena of 0.5 m sides: four 1 cm thick walls, which no kinematic fidelity takes.
  Pair pair({400, 400});
  Arena& a = pair.dynamic.arena;
  a.source = "square";
  a.panels.clear();
  for (int k = 0; k < 4; ++k) {
    const double angle = k * M_PI / 2;
    const Obstacle side =
        test::box_obstacle("side", "arena_wall", {0.01, 0.52, 0.05}, 0.255 * std::cos(angle),
                           0.255 * std::sin(angle), angle);
    a.panels.push_back(WallPanel{"arena_wall", angle - M_PI / 4, angle + M_PI / 4, side.mesh});
  }
  a.radius_m = INFINITY;  // as load_arena finds it: the nearest wall vertex
  for (const WallPanel& p : a.panels)
    for (const auto& v : p.mesh.vertices_m)
      a.radius_m = std::min(a.radius_m, std::hypot(v[0], v[1]));
  const RigidBodySimulator dynamic(pair.dynamic);
  EXPECT_NO_THROW(dynamic.check_start({0.2, 0.2, 0.0}));  // a corner a circle would not have
  std::vector<TraceRow> trace;
  dynamic.rollout({0.0, 0.1, 0.0}, 800, 1, 0, &trace);  // into the +x side
  double farthest = 0.0;
  for (const TraceRow& t : trace) farthest = std::max(farthest, t.pose.x_m);
  const double limit = 0.25 - pair.dynamic.robot.body_radius_m;
  EXPECT_LT(farthest, limit + 1e-3);
  EXPECT_GT(farthest, limit - 3e-3);
  Scene kinematic = pair.kinematic;
  kinematic.arena = a;
  EXPECT_THROW(KinematicSimulator sim(kinematic), InputError);
}

// The solver's iterations reach Bullet (3 give other bits than the preset's 10), and both stay
// near the path of a solver iterated to convergence (50) through a meeting with the wall: on
// this path, measured, 10 iterations end 0.4 mm and 3 end 1.1 mm from it after 10 s.
TEST(RigidBody, SolverIterationsConvergeOnThePath) {
  Scene scene = test::scene_with_ray_model("dynamic");
  scene.fidelity.reading_noise = false;
  scene.fidelity.wheel_noise = false;
  scene.calibration.spread.process.clear();
  EXPECT_EQ(scene.fidelity.solver_iterations, 10);
  const auto end = [&](int iterations) {
    Scene s = scene;
    s.fidelity.solver_iterations = iterations;
    return RigidBodySimulator(s).rollout({0.2, -0.2, M_PI / 4}, 1000, 1, 0, nullptr);
  };
  const Pose2 converged = end(50), preset = end(10), few = end(3);
  EXPECT_NE(few.x_m, preset.x_m);
  EXPECT_LT(distance_m(preset, converged), 1e-3);
  EXPECT_LT(distance_m(few, converged), 2e-3);
  EXPECT_GT(distance_m(converged, {0.2, -0.2, 0.0}), 0.15);  // it drove, and met the wall
}

TEST(RigidBody, OneAndTwoThreadsGiveTheSameBits) {
  for (const char* preset : {"raycast", "dynamic"}) {
    const Scene scene = test::scene_with_ray_model(preset);
    const auto sim = make_simulator(scene);
    PredictionRequest request;
    request.start = {0.2, -0.2, M_PI / 4};
    request.horizon_s = 9.0;  // it meets the wall at about 8 s
    request.samples = 6;
    request.seed = 11;
    const auto [one, two] = test::predict_on_one_and_two_threads(*sim, request);
    test::expect_same_endpoint_bits(one, two, preset);
    request.threads = 2;
    test::expect_same_endpoint_bits(two, predict(*sim, request), preset);
    // The noise is real: the rollouts differ from one another.
    EXPECT_NE(one.endpoints[0].x_m, one.endpoints[1].x_m) << preset;
  }
}

TEST(RigidBody, RefusesStartsInsideTheWallAnObstacleOrOutsideTheArena) {
  Scene scene = test::scene_with_ray_model("dynamic");
  scene.calibration.ir_ray.reflectance["crate"] = 1.0;
  scene.arena.obstacles.push_back(
      test::box_obstacle("crate", "crate", {0.05, 0.05, 0.05}, 0.2, 0.2, 0.0));
  const RigidBodySimulator sim(scene);
  EXPECT_NO_THROW(sim.check_start({0.2, -0.2, 0.0}));
  EXPECT_NE(error_of([&] {
              sim.check_start({0.38, 0.0, 0.0});
            }).find("overlap the wall"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              sim.check_start({0.2, 0.16, 0.0});
            }).find("overlap obstacle 'crate'"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              sim.check_start({0.6, 0.0, 0.0});
            }).find("outside the arena: no wall encloses it"),
            std::string::npos);
  EXPECT_THROW(sim.check_start({NAN, 0.0, 0.0}), InputError);
}

TEST(RigidBody, RefusesARobotWithoutMasses) {
  Scene scene = test::scene_with_ray_model("dynamic");
  scene.robot.wheel_inertia[1].mass_kg = 0.0;
  scene.robot.source = "light.urdf";
  EXPECT_NE(error_of([&] {
              RigidBodySimulator sim(scene);
            }).find("light.urdf: the rigid-body dynamics needs the right wheel's mass"),
            std::string::npos);
}

TEST(RigidBody, HonoursTheLookupSensorModel) {
  // Rigid-body dynamics with the lookup sensors: one Bullet ray per sensor read through the
  // table, seeing obstacles too.
  Scene scene = test::scene_with_ray_model("dynamic");
  scene.fidelity.sensor = SensorModel::lookup;
  scene.fidelity.reading_noise = false;
  scene.fidelity.wheel_noise = false;
  scene.arena.obstacles.push_back(
      test::box_obstacle("crate", "unlisted", {0.02, 0.2, 0.05}, 0.1, 0.0, 0.0));
  const RigidBodySimulator sim(scene);  // the lookup model needs no reflectances
  std::vector<TraceRow> trace;
  sim.rollout({0.0, 0.0, 0.0}, 300, 1, 0, &trace);
  // It drove towards the crate, saw it with its front sensors and turned away from it.
  int max_front = 0;
  for (const TraceRow& r : trace) max_front = std::max({max_front, r.ir[0], r.ir[7]});
  EXPECT_GT(max_front, 300);
  EXPECT_GT(std::abs(trace.back().pose.theta_rad), 0.5);
}

}  // namespace
}  // namespace foresight
