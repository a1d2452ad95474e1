// Swarms in the kinematic simulator (the file note of src/sim/kinematic_simulator.hpp): several
// robots in one arena that see each other's shells and push each other, in both IR models.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "foresight/core/error.hpp"
#include "foresight/predict/predictor.hpp"
#include "rollout/ir_sensors.hpp"
#include "rollout/planar_scenery.hpp"
#include "rollout/robot_shells.hpp"
#include "sim/kinematic_simulator.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

/// The shipped scene of `fidelity` with no noise at all (per step or per rollout): what a test
/// of order independence needs, since each robot draws from its own streams.
Scene quiet_swarm_scene(const std::string& fidelity) {
  Scene scene = load_scene({"", "", "", fidelity});
  scene.calibration.spread.process.clear();
  scene.fidelity.reading_noise = false;
  scene.fidelity.wheel_noise = false;
  return scene;
}

using test::apart_m;
using test::closest_approach_m;
using test::same_bits;
using test::swarm_of;

/// Checks that `f` throws InputError whose message contains `fragment`.
void expect_refusal(const std::function<void()>& f, const std::string& fragment) {
  const std::string message = test::error_of(f);
  EXPECT_NE(message.find(fragment), std::string::npos) << "'" << message << "'";
}

const char* const kFidelities[] = {"minimal", "raycast"};

// One robot (and one that is replayed out of sight and out of reach) has, bit for bit, what
// rollout() and rollouts() give a robot alone, its trace included.
TEST(KinematicSwarm, OneRobotHasTheBitsOfARobotAlone) {
  for (const char* fidelity : kFidelities) {
    const KinematicSimulator sim(load_scene({"", "", "", fidelity}));
    StartPose start({-0.2, 0.05, 2.9}, 0.003, 0.05);
    SwarmStart swarm;
    swarm.robots = {start};
    std::vector<TraceRow> trace;
    const Pose2 alone = sim.rollout(start, 300, 5, 2, &trace);
    Pose2 out;
    std::vector<std::vector<TraceRow>> traces;
    sim.swarm_rollout(swarm, 300, 5, 2, &out, &traces);
    EXPECT_TRUE(same_bits(out, alone)) << fidelity;
    ASSERT_EQ(traces.size(), 1u);
    ASSERT_EQ(traces[0].size(), trace.size());
    for (std::size_t k = 0; k < trace.size(); ++k) {
      EXPECT_TRUE(same_bits(traces[0][k].pose, trace[k].pose)) << fidelity << " " << k;
      EXPECT_EQ(traces[0][k].ir, trace[k].ir) << fidelity << " " << k;
    }
    std::vector<Pose2> lanes(11), side_by_side(11);
    sim.rollouts(start, 300, 5, 2, 11, lanes.data());
    sim.swarm_rollouts(swarm, 300, 5, 2, 11, side_by_side.data());
    for (int i = 0; i < 11; ++i) EXPECT_TRUE(same_bits(lanes[i], side_by_side[i])) << i;
    // A replayed robot across the arena: the other robot never comes near it in 3 s.
    swarm.replayed = {ReplayedRobot{{{0.3, 0.0, 0.0}}}};
    sim.check_swarm_start(swarm);
    sim.swarm_rollout(swarm, 300, 5, 2, &out, nullptr);
    EXPECT_TRUE(same_bits(out, alone)) << fidelity << " beside a replayed robot";
  }
}

// Two robots 0.15 m apart heading at each other: each sees the other's shell and turns away as
// the controller says; they never overlap, and they end further apart than robots that drive
// straight on (which meet after some 0.4 s and stay pressed together, 2 body radii apart).
TEST(KinematicSwarm, TwoRobotsFacingEachOtherTurnAwayAndNeverOverlap) {
  for (const char* fidelity : kFidelities) {
    Scene scene = quiet_swarm_scene(fidelity);
    const KinematicSimulator sim(scene);
    const SwarmStart swarm = swarm_of({{-0.075, 0.0, 0.0}, {0.075, 0.0, M_PI}});
    sim.check_swarm_start(swarm);
    Pose2 out[2];
    std::vector<std::vector<TraceRow>> traces;
    sim.swarm_rollout(swarm, 400, 1, 0, out, &traces);
    ASSERT_EQ(traces.size(), 2u);
    const double body_m = scene.robot.body_radius_m;
    EXPECT_GE(closest_approach_m(traces), 2.0 * body_m) << fidelity;
    // They saw each other (a front sensor read well above its nothing-in-reach value) and
    // turned: alone, robot 0 would have driven nearly straight on (the wall is 0.4 m away).
    int most = 0;
    for (const TraceRow& row : traces[0]) most = std::max({most, row.ir[0], row.ir[7]});
    EXPECT_GT(most, 150) << fidelity;
    const Pose2 alone = sim.rollout(swarm.robots[0], 400, 1, 0, nullptr);
    EXPECT_LT(std::abs(alone.theta_rad), 0.05) << fidelity;
    EXPECT_GT(std::abs(out[0].theta_rad), 0.5) << fidelity;
    EXPECT_GT(std::abs(std::remainder(out[1].theta_rad - M_PI, 2.0 * M_PI)), 0.5) << fidelity;
    // Driving straight at each other, they meet and push: pressed together, never overlapping.
    scene.controller = std::make_shared<test::ConstantController>(WheelCommand{200, 200});
    const KinematicSimulator straight(scene);
    Pose2 pressed[2];
    std::vector<std::vector<TraceRow>> pressed_traces;
    straight.swarm_rollout(swarm, 400, 1, 0, pressed, &pressed_traces);
    EXPECT_GE(closest_approach_m(pressed_traces), 2.0 * body_m - 1e-12) << fidelity;
    EXPECT_NEAR(apart_m(pressed[0], pressed[1]), 2.0 * body_m, 1e-9) << fidelity;
    EXPECT_GT(apart_m(out[0], out[1]), apart_m(pressed[0], pressed[1]) + 0.01) << fidelity;
  }
}

// Eight robots packed in the middle of the arena for 20 s, with every kind of noise: at no row
// of the trace do two of them overlap (the contacts leave at most rounding).
TEST(KinematicSwarm, ACrowdNeverOverlaps) {
  for (const char* fidelity : kFidelities) {
    const Scene scene = load_scene({"", "", "", fidelity});
    const KinematicSimulator sim(scene);
    std::vector<Pose2> poses;
    for (int j = 0; j < 8; ++j) {
      const double a = 2.0 * M_PI * j / 8.0;
      poses.push_back({0.1 * std::cos(a), 0.1 * std::sin(a), a + M_PI + 0.3});
    }
    const SwarmStart swarm = swarm_of(poses);
    sim.check_swarm_start(swarm);
    std::vector<Pose2> out(8);
    std::vector<std::vector<TraceRow>> traces;
    sim.swarm_rollout(swarm, 2000, 3, 0, out.data(), &traces);
    EXPECT_GE(closest_approach_m(traces), 2.0 * scene.robot.body_radius_m - 1e-9) << fidelity;
    for (const std::vector<TraceRow>& trace : traces)
      for (const TraceRow& row : trace)
        ASSERT_LE(std::hypot(row.pose.x_m, row.pose.y_m),
                  scene.arena.radius_m - scene.robot.body_radius_m + 1e-12);
  }
}

/// Four robots close enough to meet, and one replayed robot crossing between them.
SwarmStart busy_swarm() {
  SwarmStart s =
      swarm_of({{-0.06, -0.05, 0.4}, {0.05, -0.04, 2.6}, {0.0, 0.07, -1.7}, {-0.15, 0.12, -0.5}});
  for (StartPose& r : s.robots) r = StartPose(r.pose, 0.002, 0.03);
  ReplayedRobot crossing;
  for (int k = 0; k < 150; ++k) crossing.poses.push_back({0.2 - 0.002 * k, 0.2 - 0.001 * k, 0.0});
  s.replayed.push_back(crossing);
  return s;
}

// swarm_rollouts runs swarms side by side (eight AVX2 lanes, pairs, one alone); each must have
// exactly the bits swarm_rollout gives its stream, with noise, faults of one robot and of all,
// a sensor refresh rate, lookup tables that are not evenly spaced, and ray sensors.
TEST(KinematicSwarm, SwarmsSideBySideHaveTheBitsOfSingleSwarms) {
  std::vector<Scene> scenes(5, load_scene(SceneFiles{}));
  scenes[1].faults = parse_faults("epuck2:left=0.7@1,ir0=dead@2,epuck4:ir3=noisy:30@0.5");
  scenes[2].fidelity.sensor_refresh_hz = 64.0;
  for (IrLookupTable& table : scenes[3].calibration.ir_lookup.sensors) {
    std::vector<double> d = table.distance_m();
    d[1] = 0.5 * (d[1] + d[2]);
    table = IrLookupTable(d, table.reading(), table.noise_amplitude(), "uneven");
  }
  scenes[4] = load_scene({"", "", "", "raycast"});
  scenes[4].faults = scenes[1].faults;
  const SwarmStart swarm = busy_swarm();
  const std::size_t robots = swarm.robots.size();
  for (std::size_t s = 0; s < scenes.size(); ++s) {
    const KinematicSimulator sim(scenes[s]);
    sim.check_swarm_start(swarm);
    const std::int64_t steps = s == 4 ? 300 : 800;
    for (int count : {1, 2, 3, 8, 11}) {
      std::vector<Pose2> together(std::size_t(count) * robots);
      sim.swarm_rollouts(swarm, steps, 7, 3, count, together.data());
      for (int i = 0; i < count; ++i) {
        std::vector<Pose2> alone(robots);
        sim.swarm_rollout(swarm, steps, 7, 3 + std::uint64_t(i), alone.data(), nullptr);
        for (std::size_t j = 0; j < robots; ++j)
          EXPECT_TRUE(same_bits(alone[j], together[std::size_t(i) * robots + j]))
              << "scene " << s << ", count " << count << ", rollout " << i << ", robot " << j;
      }
    }
  }
}

// predict() of a swarm request gives the same bits on one thread and on two, for every robot.
TEST(KinematicSwarm, ThreadsDoNotChangeASwarmPrediction) {
  for (const char* fidelity : kFidelities) {
    const KinematicSimulator sim(load_scene({"", "", "", fidelity}));
    const SwarmStart swarm = busy_swarm();
    PredictionRequest request;
    request.start = swarm.robots[0].pose;
    for (std::size_t j = 1; j < swarm.robots.size(); ++j)
      request.others.push_back(swarm.robots[j].pose);
    request.replayed = swarm.replayed;
    request.horizon_s = 3.0;
    request.samples = 21;
    const auto p = test::predict_on_one_and_two_threads(sim, request);
    ASSERT_EQ(p[0].robots(), 4u);
    ASSERT_EQ(p[1].robots(), 4u);
    for (std::size_t j = 0; j < 4; ++j) {
      const std::vector<Pose2>& a = p[0].robot(j).endpoints;
      const std::vector<Pose2>& b = p[1].robot(j).endpoints;
      ASSERT_EQ(a.size(), 21u);
      ASSERT_EQ(b.size(), 21u);
      EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(Pose2)), 0)
          << fidelity << " robot " << j;
    }
    EXPECT_GT(p[0].threads_used, 0);
  }
}

// A robot's result does not depend on the others' order: with no noise (each robot draws from
// its own streams), three robots pressed together, seeing and pushing each other, give the same
// bits when robots 1 and 2 trade places in the start.
TEST(KinematicSwarm, SwappingTwoRobotsSwapsTheirResults) {
  for (const char* fidelity : kFidelities) {
    const Scene scene = quiet_swarm_scene(fidelity);
    const KinematicSimulator sim(scene);
    const double side = 2.0 * scene.robot.body_radius_m + 0.001;
    const Pose2 a{0.0, 0.0, 0.3}, b{side, 0.0, 2.9}, c{0.5 * side, 0.866 * side, -1.6};
    SwarmStart abc = swarm_of({a, b, c}), acb = swarm_of({a, c, b});
    abc.replayed = acb.replayed = busy_swarm().replayed;
    std::vector<std::vector<TraceRow>> t_abc, t_acb;
    Pose2 o_abc[3], o_acb[3];
    sim.swarm_rollout(abc, 600, 1, 0, o_abc, &t_abc);
    sim.swarm_rollout(acb, 600, 1, 0, o_acb, &t_acb);
    EXPECT_TRUE(same_bits(o_abc[0], o_acb[0])) << fidelity;
    EXPECT_TRUE(same_bits(o_abc[1], o_acb[2])) << fidelity;
    EXPECT_TRUE(same_bits(o_abc[2], o_acb[1])) << fidelity;
    int contacts = 0;  // rows at which some pair touches: the contacts did act
    for (std::size_t k = 0; k < t_abc[0].size(); ++k) {
      EXPECT_EQ(t_abc[1][k].ir, t_acb[2][k].ir) << fidelity << " " << k;
      contacts += closest_approach_m({{t_abc[0][k]}, {t_abc[1][k]}, {t_abc[2][k]}}) <
                  2.0 * scene.robot.body_radius_m + 1e-9;
    }
    EXPECT_GT(contacts, 0) << fidelity;
  }
}

// A replayed robot is where its path says at every step (held past the end): the simulated
// robot's readings at step k are those of its pose then with the replayed shell at pose k of
// the path; driving at it, the simulated robot turns away; it is never inside it.
TEST(KinematicSwarm, ReplayedNeighboursAreSeenWhereTheirPathsSay) {
  for (const char* fidelity : kFidelities) {
    Scene scene = quiet_swarm_scene(fidelity);
    scene.fidelity.sensor_refresh_hz = 0.0;  // readings of step k taken at step k
    const KinematicSimulator sim(scene);
    SwarmStart swarm = swarm_of({{-0.1, 0.0, 0.0}});
    ReplayedRobot coming;
    for (int k = 0; k < 60; ++k) coming.poses.push_back({0.08 - 0.0005 * k, 0.01, M_PI});
    swarm.replayed = {coming};
    sim.check_swarm_start(swarm);
    Pose2 out;
    std::vector<std::vector<TraceRow>> traces;
    sim.swarm_rollout(swarm, 300, 1, 0, &out, &traces);
    const std::vector<TraceRow>& trace = traces[0];
    Rng rng(1, 0);
    int seen = 0;
    for (std::size_t k = 0; k < trace.size(); ++k) {
      const Pose2& at = k == 0 ? swarm.robots[0].pose : trace[k - 1].pose;
      const Pose2& there = coming.poses[std::min(k, coming.poses.size() - 1)];
      ProximityReadings expected, without;
      sim.read_sensors(at, rng, expected, {there});
      sim.read_sensors(at, rng, without);
      EXPECT_EQ(trace[k].ir, expected) << fidelity << " " << k;
      seen += expected != without;
      const Pose2& next = coming.poses[std::min(k + 1, coming.poses.size() - 1)];
      EXPECT_GE(apart_m(trace[k].pose, next), 2.0 * scene.robot.body_radius_m - 1e-12);
    }
    EXPECT_GT(seen, 10) << fidelity;
    EXPECT_GT(std::abs(out.theta_rad), 0.3) << fidelity;
    const Pose2 alone = sim.rollout(swarm.robots[0], 300, 1, 0, nullptr);
    EXPECT_LT(std::abs(alone.theta_rad), 0.05) << fidelity;  // it drives nearly straight
  }
}

// The lookup model reads another robot's shell by one rule in every fidelity
// (shell_lookup_reading): the minimal simulator's lanes and IrSensors' lookup mode (that of a
// rigid-body fidelity with sensor = lookup) agree, reading by reading, with a robot 40 to 80 mm
// ahead of the sensors; and the rule scales the reflected part by the shell's ratio.
TEST(KinematicSwarm, TheLookupModelReadsAShellAsIrSensorsDo) {
  const Scene scene = quiet_swarm_scene("minimal");
  const KinematicSimulator sim(scene);
  std::vector<double> heights_m;
  for (const IrMount& m : scene.robot.ir) heights_m.push_back(m.z_m);
  const IrSensors sensors(scene, std::make_shared<PlanarScenery>(
                                     scene.arena, nullptr, scene.calibration.source, heights_m));
  const double rho = shell_reflectance(scene.calibration, SensorModel::lookup);
  ASSERT_LT(rho, 0.9);  // a shell darker than the table's surface: the rule shows
  int scaled = 0;
  for (double ahead_m = 0.075; ahead_m <= 0.115; ahead_m += 0.01) {
    const Pose2 at{0.0, 0.0, 0.0}, other{ahead_m, 0.005, 0.0};
    Rng rng(1, 0);
    ProximityReadings by_lanes, by_sensors, unscaled;
    sim.read_sensors(at, rng, by_lanes, {other});
    const double x[] = {other.x_m}, y[] = {other.y_m};
    const ShellCircles shells{x, y, 1, scene.robot.body_height_m, rho};
    sensors.read(RigidTransform::planar(at), rng, by_sensors, nullptr, &shells);
    const ShellCircles white{x, y, 1, scene.robot.body_height_m, 1.0};
    sensors.read(RigidTransform::planar(at), rng, unscaled, nullptr, &white);
    for (int i = 0; i < kIrSensorCount; ++i) {
      EXPECT_LE(std::abs(by_lanes[i] - by_sensors[i]), 1) << ahead_m << " sensor " << i;
      scaled += by_sensors[i] < unscaled[i];
    }
  }
  EXPECT_GT(scaled, 4);
}

// A replayed robot pushes a simulated one (standing still) along the line of their centres and
// is not pushed itself: the simulated robot stays exactly two body radii ahead of it.
TEST(KinematicSwarm, AReplayedRobotPushesAndIsNotPushed) {
  Scene scene = quiet_swarm_scene("minimal");
  scene.controller = std::make_shared<test::ConstantController>(WheelCommand{0, 0});
  const KinematicSimulator sim(scene);
  SwarmStart swarm = swarm_of({{0.0, 0.0, 1.0}});
  ReplayedRobot pusher;
  for (int k = 0; k <= 150; ++k) pusher.poses.push_back({-0.1 + 0.001 * k, 0.0, 0.0});
  swarm.replayed = {pusher};
  std::vector<std::vector<TraceRow>> traces;
  Pose2 out;
  sim.swarm_rollout(swarm, 150, 1, 0, &out, &traces);
  const double apart = 2.0 * scene.robot.body_radius_m;
  int pushed = 0;
  for (std::size_t k = 0; k < 150; ++k) {
    const Pose2& p = traces[0][k].pose;
    const double x = std::max(0.0, pusher.poses[k + 1].x_m + apart);
    EXPECT_NEAR(p.x_m, x, 1e-12) << k;
    EXPECT_EQ(p.y_m, 0.0) << k;
    EXPECT_EQ(p.theta_rad, 1.0) << k;  // contacts move positions only
    pushed += p.x_m > 0.0;
  }
  EXPECT_GT(pushed, 50);
}

// A fault that names robot 2 hits robot 2 only: robot 1 keeps its bits, and so does a robot
// alone (robot 1 of a swarm of one); a fault that names robot 1 hits the robot alone.
TEST(KinematicSwarm, AFaultNamingARobotHitsThatRobotOnly) {
  const Scene healthy = load_scene(SceneFiles{});
  Scene faulty = healthy;
  faulty.faults = parse_faults("epuck2:left=0.5@0.2");
  const KinematicSimulator h(healthy), f(faulty);
  const SwarmStart swarm = swarm_of({{-0.25, 0.0, M_PI / 2}, {0.25, 0.0, M_PI / 2}});
  Pose2 a[2], b[2];
  h.swarm_rollout(swarm, 100, 3, 1, a, nullptr);
  f.swarm_rollout(swarm, 100, 3, 1, b, nullptr);
  EXPECT_TRUE(same_bits(a[0], b[0]));
  EXPECT_GT(apart_m(a[1], b[1]), 0.005);
  EXPECT_TRUE(same_bits(h.rollout(swarm.robots[0], 100, 3, 1, nullptr),
                        f.rollout(swarm.robots[0], 100, 3, 1, nullptr)));
  Scene first = healthy;
  first.faults = parse_faults("epuck1:left=0.5@0.2");
  const Pose2 hit = KinematicSimulator(first).rollout(swarm.robots[0], 100, 3, 1, nullptr);
  EXPECT_GT(apart_m(hit, h.rollout(swarm.robots[0], 100, 3, 1, nullptr)), 0.005);
}

// Starts that overlap, lie outside the arena or mix run times are refused, naming the robots;
// and a calibration without the shell's reflectance cannot run a swarm.
TEST(KinematicSwarm, RefusesBadStarts) {
  const Scene scene = load_scene(SceneFiles{});
  const KinematicSimulator sim(scene);
  const double r = scene.robot.body_radius_m;
  expect_refusal(
      [&] {
        sim.check_swarm_start(swarm_of({{0.0, 0.0, 0.0}, {1.9 * r, 0.0, 0.0}}));
      },
      "robot 1 at (0, 0) m and robot 2 at");
  expect_refusal(
      [&] {
        sim.check_swarm_start(swarm_of({{0.0, 0.0, 0.0}, {0.5, 0.0, 0.0}}));
      },
      "robot 2: start pose");
  SwarmStart replayed = swarm_of({{0.0, 0.0, 0.0}});
  replayed.replayed = {ReplayedRobot{{{0.05, 0.0, 0.0}}}};
  expect_refusal([&] { sim.check_swarm_start(replayed); }, "robot 2 at");
  Scene bare = scene;
  bare.calibration.ir_ray.reflectance.erase("epuck_shell");
  const KinematicSimulator no_shell(bare);
  const SwarmStart two = swarm_of({{-0.2, 0.0, 0.0}, {0.2, 0.0, 0.0}});
  EXPECT_THROW(no_shell.check_swarm_start(two), InputError);
  Pose2 out[2];
  EXPECT_THROW(no_shell.swarm_rollout(two, 10, 1, 0, out, nullptr), InputError);
  no_shell.check_swarm_start(swarm_of({{0.0, 0.0, 0.0}}));  // a robot alone needs no shell
}

}  // namespace
}  // namespace foresight
