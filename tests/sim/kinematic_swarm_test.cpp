// Swarms in the kinematic simulator (the file note of src/sim/kinematic_simulator.hpp): several
// robots in one arena that see each other's shells and push each other, in both IR models.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "foresight/core/error.hpp"
#include "foresight/predict/predictor.hpp"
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

SwarmStart swarm_of(const std::vector<Pose2>& poses) {
  SwarmStart s;
  for (const Pose2& p : poses) s.robots.emplace_back(p);
  return s;
}

bool same_bits(const Pose2& a, const Pose2& b) { return std::memcmp(&a, &b, sizeof(Pose2)) == 0; }

double apart_m(const Pose2& a, const Pose2& b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m); }

/// The smallest distance between any two robots at any row of `traces`.
double closest_approach_m(const std::vector<std::vector<TraceRow>>& traces) {
  double closest = INFINITY;
  for (std::size_t k = 0; k < traces[0].size(); ++k)
    for (std::size_t i = 0; i < traces.size(); ++i)
      for (std::size_t j = i + 1; j < traces.size(); ++j)
        closest = std::min(closest, apart_m(traces[i][k].pose, traces[j][k].pose));
  return closest;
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

}  // namespace
}  // namespace foresight
