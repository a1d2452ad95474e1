// Swarms in the rigid-body fidelity (RigidBodySimulator::swarm_rollout): one robot is a robot
// alone, robots see and push one another and never overlap, replayed robots are seen and not
// pushed, and the bits do not depend on the thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "foresight/control/fault.hpp"
#include "foresight/core/error.hpp"
#include "foresight/predict/predictor.hpp"
#include "sim/bullet/bullet_test_support.hpp"
#include "sim/bullet/rigid_body_simulator.hpp"
#include "support/test_support.hpp"

// A namespace of its own: the unity build puts this file beside the other Bullet tests.
namespace foresight::rigid_body_swarm_test {
namespace {

using test::apart_m;
using test::closest_approach_m;
using test::same_bits;
using test::swarm_of;

void expect_same_trace(const std::vector<TraceRow>& a, const std::vector<TraceRow>& b,
                       const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_TRUE(same_bits(a[k].pose, b[k].pose)) << what << ", step " << k;
    ASSERT_EQ(a[k].ir, b[k].ir) << what << ", step " << k;
    ASSERT_EQ(a[k].command.left_steps_s, b[k].command.left_steps_s) << what << ", step " << k;
    ASSERT_EQ(a[k].command.right_steps_s, b[k].command.right_steps_s) << what << ", step " << k;
  }
}

/// The shipped dynamic scene (its calibration holds the shell's reflectance).
Scene dynamic_scene() {
  Scene s = test::scene_with_ray_model("dynamic");
  EXPECT_EQ(s.calibration.ir_ray.reflectance.count("epuck_shell"), 1u);
  return s;
}

/// The dynamic scene without noise, every robot commanded `command` whatever it reads.
Scene constant_scene(WheelCommand command) {
  Scene s = dynamic_scene();
  s.fidelity.reading_noise = false;
  s.fidelity.wheel_noise = false;
  s.calibration.spread.process.clear();
  s.controller = std::make_shared<test::ConstantController>(command);
  return s;
}

// Two bodies touch when their centres are 2 body radii apart. The bound below lets them come
// closer by 1 mm: the hull is the mesh with rounded edges, the chassis rests pitched back about
// the axle (its footprint leans a few tenths of a millimetre off the axle point, which is the
// pose), and the contact solver keeps a small penetration (split impulses correct it over
// steps); the same allowance as for a robot against the wall (rigid_body_simulator_test.cpp).
// Two bodies that had merged would come closer by centimetres.
constexpr double kContactSlopM = 1e-3;
// Face to face, two resting bodies touch farther apart than 2 body radii: the chassis rests
// pitched back about the axle, so its lower front edge reaches about 1.5 mm ahead of the body
// radius (measured: they stop 73.0 mm apart, against 2 r = 70 mm). Within this they touch.
constexpr double kFaceToFaceM = 4e-3;

TEST(RigidBodySwarm, OneRobotGivesTheBitsOfARobotAlone) {
  // The shipped noise (per step and per rollout), a moving start with a start uncertainty, and
  // a fault: for robot 0 of a swarm, rollout() and swarm_rollout() give the same trace, bit for
  // bit. A fault naming robot 1 (epuck1) hits it as a fault naming none does.
  for (const char* fault : {"left=0.5@1", "epuck1:left=0.5@1"}) {
    Scene scene = dynamic_scene();
    scene.faults = parse_faults(fault);
    const RigidBodySimulator sim(scene);
    StartPose from{Pose2{0.1, -0.05, 1.0}, 0.01, 0.05};
    from.moving = true;
    for (std::uint64_t stream : {0u, 7u}) {
      std::vector<TraceRow> alone;
      const Pose2 end = sim.rollout(from, 300, 5, stream, &alone);
      SwarmStart start;
      start.robots = {from};
      Pose2 out;
      std::vector<std::vector<TraceRow>> traces;
      sim.swarm_rollout(start, 300, 5, stream, &out, &traces);
      EXPECT_TRUE(same_bits(end, out)) << fault;
      ASSERT_EQ(traces.size(), 1u);
      expect_same_trace(alone, traces[0], fault);
    }
  }
  // A fault naming another robot leaves robot 0 healthy.
  Scene healthy = dynamic_scene(), other = dynamic_scene();
  other.faults = parse_faults("epuck2:left=0.5");
  const Pose2 a = RigidBodySimulator(healthy).rollout({0.1, -0.05, 1.0}, 300, 5, 0, nullptr);
  const Pose2 b = RigidBodySimulator(other).rollout({0.1, -0.05, 1.0}, 300, 5, 0, nullptr);
  EXPECT_TRUE(same_bits(a, b));
}

TEST(RigidBodySwarm, EachRobotDrawsFromItsOwnStreamsWithItsOwnFaults) {
  // With the shipped noise, a start uncertainty and faults: robot 1 of a swarm (near the wall,
  // far from robot 0) reads at its first step what a robot alone reads on stream
  // s + kRobotStreamStride with epuck2's faults (its drawn start, sensor gains and reading
  // noise, and the noisy sensor's fault stream). Its motion is its own too: its whole trace is
  // the same whichever robot 0 is (the solver's order, ReservedSolver).
  Scene scene = dynamic_scene();
  scene.faults = parse_faults("epuck2:ir3=noisy:200,epuck2:right=0.7");
  const RigidBodySimulator sim(scene);
  Scene faulty = scene;
  faulty.faults = parse_faults("ir3=noisy:200,right=0.7");
  const RigidBodySimulator alone_faulty(faulty);
  const StartPose near_wall{Pose2{0.35, 0.0, 0.0}, 0.005, 0.1};
  std::vector<TraceRow> alone;
  alone_faulty.rollout(near_wall, 1, 3, 4 + kRobotStreamStride, &alone);
  std::vector<std::vector<TraceRow>> first, second;
  for (const Pose2& zero : {Pose2{-0.2, 0.0, M_PI}, Pose2{-0.1, -0.2, 1.0}}) {
    SwarmStart start;
    start.robots = {StartPose{zero, 0.01, 0.1}, near_wall};
    Pose2 out[2];
    std::vector<std::vector<TraceRow>>& traces = first.empty() ? first : second;
    sim.swarm_rollout(start, 300, 3, 4, out, &traces);
  }
  EXPECT_EQ(first[1][0].ir, alone[0].ir);
  EXPECT_GT(first[1][0].ir[0], 150);  // it sees the wall (nothing in range reads about 60)
  EXPECT_NE(first[0][0].ir, alone[0].ir);
  expect_same_trace(first[1], second[1], "robot 1 beside another robot 0");
  // epuck2's right wheel at 0.7: robot 1 turns right (clockwise) where the healthy robot 0
  // drives on.
  EXPECT_NE(first[1][10].command.right_steps_s, first[1][10].command.left_steps_s);
}

TEST(RigidBodySwarm, RobotsThatNeverTouchHaveTheSameBitsInAnyOrder) {
  // Without noise (so that a robot's streams, which go with its index, do not matter), three
  // robots that never touch: each ends with the same bits whichever index it has. (Robots in
  // contact do depend on the order by the solver's tolerance: Bullet's sequential impulses visit
  // the contacts in the order the bodies came into the world; measured, two robots pushing each
  // other for 3 s end 1.5 um apart between the two orders.)
  const Scene scene = constant_scene({300, 300});
  const RigidBodySimulator sim(scene);
  const Pose2 poses[3] = {{-0.1, 0.0, 0.0}, {0.0, 0.2, 0.0}, {0.1, -0.2, 2.0}};
  const int orders[2][3] = {{0, 1, 2}, {2, 0, 1}};
  Pose2 ends[2][3];
  for (int o = 0; o < 2; ++o) {
    SwarmStart start;
    for (int j : orders[o]) start.robots.push_back(StartPose{poses[j]});
    Pose2 out[3];
    std::vector<std::vector<TraceRow>> traces;
    sim.swarm_rollout(start, 300, 1, 0, out, &traces);
    for (int j = 0; j < 3; ++j) ends[o][orders[o][j]] = out[j];
    for (std::size_t k = 0; k < traces[0].size(); ++k)
      for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j)
          ASSERT_GT(apart_m(traces[i][k].pose, traces[j][k].pose),
                    2 * scene.robot.body_radius_m + kFaceToFaceM + 5e-3)
              << "they never touch";
  }
  for (int j = 0; j < 3; ++j) EXPECT_TRUE(same_bits(ends[0][j], ends[1][j])) << "robot " << j;
}

TEST(RigidBodySwarm, TwoRobotsFacingEachOtherTurnAwayAndNeverOverlap) {
  // 0.15 m apart, facing, driving at each other at 26 mm/s: each sees the other's shell with
  // its front sensors (within the last few millimetres: the shell reflects 0.59 of the white
  // wall) and the controller (Braitenberg) turns it away, within 2.5 s, where a robot alone on
  // the same path still heads straight on (the wall is 0.3 m ahead of it). The shipped noise.
  const Scene scene = dynamic_scene();
  const RigidBodySimulator sim(scene);
  const SwarmStart start = swarm_of({{-0.075, 0.0, 0.0}, {0.075, 0.0, M_PI}});
  ASSERT_NO_THROW(sim.check_swarm_start(start));
  const double r = scene.robot.body_radius_m;
  for (std::uint64_t stream : {0u, 1u, 2u}) {
    Pose2 out[2];
    std::vector<std::vector<TraceRow>> traces;
    sim.swarm_rollout(start, 400, 9, stream, out, &traces);
    ASSERT_EQ(traces.size(), 2u);
    ASSERT_EQ(traces[0].size(), 400u);
    for (std::size_t k = 0; k < traces[0].size(); ++k)
      ASSERT_GT(apart_m(traces[0][k].pose, traces[1][k].pose), 2 * r - kContactSlopM)
          << "stream " << stream << ", step " << k;
    std::vector<TraceRow> alone;
    sim.rollout(start.robots[0], 250, 9, stream, &alone);
    for (int j = 0; j < 2; ++j) {
      const auto& t = traces[j];
      int front = 0;
      for (std::size_t k = 0; k < 250; ++k) front = std::max({front, t[k].ir[0], t[k].ir[7]});
      EXPECT_GT(front, 1000) << "robot " << j << " saw the other close up";
      // Turned by 2.5 s, where alone it still heads straight on.
      const double turned = wrap_angle(t[249].pose.theta_rad - start.robots[j].pose.theta_rad);
      EXPECT_GT(std::abs(turned), 0.5) << "robot " << j << ", stream " << stream;
    }
    EXPECT_LT(std::abs(wrap_angle(alone.back().pose.theta_rad)), 0.1) << "stream " << stream;
    // They moved apart again.
    EXPECT_GT(apart_m(out[0], out[1]), closest_approach_m(traces) + 0.02) << "stream " << stream;
  }
}

TEST(RigidBodySwarm, TwoRobotsPushedIntoContactDoNotInterpenetrate) {
  // Commanded straight at each other whatever they read: they meet, push, and stay jammed body
  // to body, never closer than the bodies allow.
  for (const WheelCommand command : {WheelCommand{400, 400}, WheelCommand{800, 800}}) {
    const Scene scene = constant_scene(command);
    const RigidBodySimulator sim(scene);
    const double r = scene.robot.body_radius_m;
    for (const double heading : {0.0, 0.7}) {
      const double c = std::cos(heading), s = std::sin(heading);
      const SwarmStart start =
          swarm_of({{-0.075 * c, -0.075 * s, heading}, {0.075 * c, 0.075 * s, heading + M_PI}});
      Pose2 out[2];
      std::vector<std::vector<TraceRow>> traces;
      sim.swarm_rollout(start, 500, 1, 0, out, &traces);
      for (std::size_t k = 0; k < traces[0].size(); ++k)
        ASSERT_GT(apart_m(traces[0][k].pose, traces[1][k].pose), 2 * r - kContactSlopM)
            << "step " << k << ", heading " << heading;
      EXPECT_LT(apart_m(out[0], out[1]), 2 * r + kFaceToFaceM) << "they met and stayed there";
      // Pushing as hard as each other, they stay about where they met (within 1 cm).
      EXPECT_LT(std::hypot(out[0].x_m + out[1].x_m, out[0].y_m + out[1].y_m) / 2, 0.01);
    }
  }
}

TEST(RigidBodySwarm, FiveRobotsInTheArenaNeverOverlap) {
  // Five robots as in the recorded swarm runs (scattered starts, the shipped noise and
  // controller), 20 s: however they meet, jam or push, no two bodies overlap at any step.
  const Scene scene = dynamic_scene();
  const RigidBodySimulator sim(scene);
  const SwarmStart start = swarm_of({{0.2, -0.2, M_PI / 4},
                                     {-0.2, 0.2, -M_PI / 2},
                                     {0.2, 0.2, M_PI},
                                     {-0.2, -0.2, 0.0},
                                     {0.0, 0.0, M_PI / 2}});
  ASSERT_NO_THROW(sim.check_swarm_start(start));
  const double r = scene.robot.body_radius_m;
  double closest = INFINITY;
  for (std::uint64_t stream : {0u, 1u}) {
    Pose2 out[5];
    std::vector<std::vector<TraceRow>> traces;
    sim.swarm_rollout(start, 2000, 2, stream, out, &traces);
    for (std::size_t k = 0; k < traces[0].size(); ++k)
      for (int i = 0; i < 5; ++i)
        for (int j = i + 1; j < 5; ++j) {
          const double d = apart_m(traces[i][k].pose, traces[j][k].pose);
          closest = std::min(closest, d);
          ASSERT_GT(d, 2 * r - kContactSlopM) << "robots " << i << ", " << j << ", step " << k;
        }
  }
  EXPECT_LT(closest, 2 * r + 0.02);  // and some did come close
}

/// A replayed robot standing at `pose` for the whole rollout.
ReplayedRobot standing(const Pose2& pose) { return ReplayedRobot{{pose}}; }

TEST(RigidBodySwarm, AReplayedRobotIsSeenAndTurnedFrom) {
  // A robot drives at a replayed robot standing 0.125 m ahead: it sees its shell, turns away
  // within 2.5 s as a robot alone does not, and never enters it.
  const Scene scene = dynamic_scene();
  const RigidBodySimulator sim(scene);
  SwarmStart start = swarm_of({{-0.075, 0.0, 0.0}});
  const Pose2 parked{0.05, 0.0, M_PI};
  start.replayed.push_back(standing(parked));
  ASSERT_NO_THROW(sim.check_swarm_start(start));
  Pose2 out;
  std::vector<std::vector<TraceRow>> traces;
  sim.swarm_rollout(start, 400, 9, 0, &out, &traces);
  ASSERT_EQ(traces.size(), 1u);  // a trace per simulated robot
  int front = 0;
  double closest = INFINITY;
  for (const TraceRow& t : traces[0]) {
    front = std::max({front, t.ir[0], t.ir[7]});
    closest = std::min(closest, apart_m(t.pose, parked));
  }
  EXPECT_GT(front, 1000);
  EXPECT_GT(closest, 2 * scene.robot.body_radius_m - kContactSlopM);
  EXPECT_GT(std::abs(wrap_angle(traces[0][249].pose.theta_rad)), 0.5);
  std::vector<TraceRow> alone;
  sim.rollout(start.robots[0], 250, 9, 0, &alone);
  EXPECT_LT(std::abs(wrap_angle(alone.back().pose.theta_rad)), 0.1);
}

TEST(RigidBodySwarm, AReplayedRobotIsNotPushed) {
  // Driven straight into a replayed robot that stands still: the simulated robot is stopped at
  // its body and stays there, pushing, never entering it.
  const Scene scene = constant_scene({600, 600});
  const RigidBodySimulator sim(scene);
  const double r = scene.robot.body_radius_m;
  SwarmStart start = swarm_of({{-0.1, 0.0, 0.0}});
  const Pose2 parked{0.0, 0.0, M_PI / 2};
  start.replayed.push_back(standing(parked));
  Pose2 out;
  std::vector<std::vector<TraceRow>> traces;
  sim.swarm_rollout(start, 400, 1, 0, &out, &traces);
  double closest = INFINITY;
  for (const TraceRow& t : traces[0]) closest = std::min(closest, apart_m(t.pose, parked));
  EXPECT_GT(closest, 2 * r - kContactSlopM);
  EXPECT_LT(apart_m(out, parked), 2 * r + kFaceToFaceM);  // still against it after 4 s
}

TEST(RigidBodySwarm, AReplayedRobotMovingAlongItsPathPushesTheOthers) {
  // A replayed robot driving at 10 cm/s through a robot that stands still (commanded 0): it
  // pushes it out of its way, and no body enters the other.
  const Scene scene = constant_scene({0, 0});
  const RigidBodySimulator sim(scene);
  const double r = scene.robot.body_radius_m;
  SwarmStart start = swarm_of({{0.0, 0.0, M_PI / 2}});
  ReplayedRobot mover;
  for (int k = 0; k <= 200; ++k) mover.poses.push_back({-0.15 + 0.001 * k, 0.01, 0.0});
  start.replayed.push_back(mover);
  Pose2 out;
  std::vector<std::vector<TraceRow>> traces;
  sim.swarm_rollout(start, 300, 1, 0, &out, &traces);
  for (std::size_t k = 0; k < traces[0].size(); ++k) {
    const Pose2& at = mover.poses[std::min<std::size_t>(k + 1, mover.poses.size() - 1)];
    ASSERT_GT(apart_m(traces[0][k].pose, at), 2 * r - kContactSlopM) << "step " << k;
  }
  EXPECT_GT(out.x_m, 0.02);  // pushed along +x, ahead of the path's end (0.05, 0.01)
}

TEST(RigidBodySwarm, OneAndTwoThreadsGiveTheSameBits) {
  const Scene scene = dynamic_scene();
  const RigidBodySimulator sim(scene);
  PredictionRequest request;
  request.start = {-0.075, 0.0, 0.0};
  request.others = {{0.075, 0.0, M_PI}, {0.0, 0.2, -M_PI / 2}};
  request.replayed.push_back(standing({0.0, -0.2, 0.0}));
  request.horizon_s = 3.0;
  request.samples = 6;
  request.seed = 11;
  const auto [one, two] = test::predict_on_one_and_two_threads(sim, request);
  ASSERT_EQ(one.robots(), 3u);
  ASSERT_EQ(two.robots(), 3u);
  for (std::size_t j = 0; j < 3; ++j) {
    const auto& a = one.robot(j).endpoints;
    const auto& b = two.robot(j).endpoints;
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(Pose2)), 0) << "robot " << j;
    EXPECT_NE(a[0].x_m, a[1].x_m) << "robot " << j << ": the noise is real";
  }
}

TEST(RigidBodySwarm, RefusesOverlappingStartsAndAShellWithoutReflectance) {
  Scene scene = dynamic_scene();
  const RigidBodySimulator sim(scene);
  EXPECT_NE(test::error_of([&] {
              sim.check_swarm_start(swarm_of({{0.0, 0.0, 0.0}, {0.05, 0.0, 0.0}}));
            }).find("robot 1 at (0, 0) m and robot 2 at (0.05, 0) m overlap"),
            std::string::npos);
  SwarmStart with_replayed = swarm_of({{0.0, 0.0, 0.0}});
  with_replayed.replayed.push_back(standing({0.0, 0.06, 0.0}));
  EXPECT_NE(test::error_of([&] {
              sim.check_swarm_start(with_replayed);
            }).find("robot 2 at (0, 0.06) m overlap"),
            std::string::npos);
  EXPECT_NE(test::error_of([&] {
              sim.check_swarm_start(swarm_of({{0.0, 0.0, 0.0}, {0.38, 0.0, 0.0}}));
            }).find("robot 2: start pose (0.38, 0) m is outside the arena"),
            std::string::npos);
  scene.calibration.ir_ray.reflectance.erase("epuck_shell");
  scene.calibration.source = "cal.yaml";
  const RigidBodySimulator no_shell(scene);
  const SwarmStart two = swarm_of({{-0.1, 0.0, 0.0}, {0.1, 0.0, 0.0}});
  EXPECT_NE(test::error_of([&] {
              no_shell.check_swarm_start(two);
            }).find("cal.yaml: surface 'epuck_shell'"),
            std::string::npos);
  EXPECT_NO_THROW(no_shell.check_swarm_start(swarm_of({{0.0, 0.0, 0.0}})));  // a robot alone
}

}  // namespace
}  // namespace foresight::rigid_body_swarm_test
