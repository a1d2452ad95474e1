#include "sim/kinematic_simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "foresight/core/error.hpp"
#include "foresight/core/rng.hpp"
#include "foresight/io/shipped_files.hpp"
#include "foresight/model/arena.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

using test::ConstantController;

/// The shipped scene without noise (per step or per rollout), with the URDF's nominal wheels
/// and no motor lag (the geometry these tests check against).
Scene noiseless_scene() {
  Scene scene = load_scene(SceneFiles{});
  scene.calibration.spread.process.clear();
  scene.fidelity.reading_noise = false;
  scene.fidelity.wheel_noise = false;
  scene.calibration.wheels.present = false;
  scene.calibration.motor.lag_time_constant_s = 0.0;
  return scene;
}

double metres_per_second(const Scene& s, int steps_s) {
  return steps_s * 2.0 * M_PI / s.calibration.motor.steps_per_revolution * s.robot.wheel_radius_m;
}

TEST(KinematicSimulator, DrivesStraightAt200StepsPerSecond) {
  const Scene scene = noiseless_scene();
  const KinematicSimulator sim(scene);
  const Pose2 end = sim.rollout({-0.1, 0.05, 0.3}, 200, 1, 0, nullptr);  // 2 s
  const double d = 2.0 * metres_per_second(scene, 200);
  EXPECT_NEAR(d, 2.0 * 0.2 * 2 * M_PI * 0.0205, 1e-12);  // 200 steps/s of 1000 per turn
  EXPECT_NEAR(end.x_m, -0.1 + d * std::cos(0.3), 1e-12);
  EXPECT_NEAR(end.y_m, 0.05 + d * std::sin(0.3), 1e-12);
  EXPECT_NEAR(end.theta_rad, 0.3, 1e-14);
}

TEST(KinematicSimulator, SpinsInPlace) {
  Scene scene = noiseless_scene();
  scene.controller = std::make_shared<ConstantController>(WheelCommand{-200, 200});
  const KinematicSimulator sim(scene);
  const Pose2 end = sim.rollout({0.1, 0.1, 0.0}, 100, 1, 0, nullptr);  // 1 s
  const double w = 2.0 * metres_per_second(scene, 200) / scene.robot.wheel_separation_m;
  EXPECT_NEAR(end.x_m, 0.1, 1e-14);
  EXPECT_NEAR(end.y_m, 0.1, 1e-14);
  EXPECT_NEAR(end.theta_rad, w, 1e-12);
}

/// Checks that `end` is, to 1e-12, the pose after `t_s` on the exact arc of speed `v` (m/s) and
/// turn rate `w` (rad/s) from the origin facing +x: the closed form constant commands must give.
void expect_on_arc(const Pose2& end, double v, double w, double t_s) {
  EXPECT_NEAR(end.x_m, v / w * std::sin(w * t_s), 1e-12);
  EXPECT_NEAR(end.y_m, v / w * (1.0 - std::cos(w * t_s)), 1e-12);
  EXPECT_NEAR(end.theta_rad, w * t_s, 1e-12);
}

TEST(KinematicSimulator, FollowsTheExactArc) {
  Scene scene = noiseless_scene();
  scene.controller = std::make_shared<ConstantController>(WheelCommand{100, 300});
  const KinematicSimulator sim(scene);
  const Pose2 end = sim.rollout({0.0, 0.0, 0.0}, 150, 1, 0, nullptr);  // 1.5 s
  const double v = (metres_per_second(scene, 100) + metres_per_second(scene, 300)) / 2.0;
  const double w = (metres_per_second(scene, 300) - metres_per_second(scene, 100)) /
                   scene.robot.wheel_separation_m;
  expect_on_arc(end, v, w, 1.5);
}

TEST(KinematicSimulator, TheWallIsAHardBoundary) {
  Scene scene = noiseless_scene();
  scene.controller = std::make_shared<ConstantController>(WheelCommand{500, 500});
  const KinematicSimulator sim(scene);
  std::vector<TraceRow> trace;
  sim.rollout({0.0, 0.0, 1.0}, 3000, 1, 0, &trace);
  const double limit = scene.arena.radius_m - scene.robot.body_radius_m;
  double closest = 0.0;
  for (const TraceRow& r : trace) {
    ASSERT_LE(std::hypot(r.pose.x_m, r.pose.y_m), limit + 1e-12) << "step " << r.step;
    closest = std::max(closest, std::hypot(r.pose.x_m, r.pose.y_m));
  }
  EXPECT_NEAR(closest, limit, 1e-12);  // it did reach the wall
}

/// The robot pose that puts IR mount `m` at (sx, sy) with its axis along `axis_rad` (world).
Pose2 pose_with_sensor_at(const IrMount& m, double sx, double sy, double axis_rad) {
  const double theta = axis_rad - m.heading_rad;
  return {sx - (std::cos(theta) * m.x_m - std::sin(theta) * m.y_m),
          sy - (std::sin(theta) * m.x_m + std::cos(theta) * m.y_m), theta};
}

TEST(KinematicSimulator, SensorsSeeTheWallFaceOnAtTheTableDistance) {
  const Scene scene = noiseless_scene();
  const KinematicSimulator sim(scene);
  const IrMount& m = scene.robot.ir[7];  // front-left, heading 17.1 deg
  // Put the robot so that IR7's axis is radial and its sensor sits 15 mm from the wall.
  // The sensor's axis points along +x in the world.
  const Pose2 pose = pose_with_sensor_at(m, scene.arena.radius_m - 0.015, 0.0, 0.0);
  Rng rng(1, 0);
  ProximityReadings p{};
  sim.read_sensors(pose, rng, p);
  const double expected = scene.calibration.ir_lookup.sensors[7].reading_at(0.015);
  EXPECT_EQ(p[7], static_cast<int>(std::lround(expected)));
  EXPECT_GT(p[7], 300);  // close enough to steer
  // IR3 looks backwards across the arena: it sees only ambient light.
  EXPECT_EQ(p[3],
            static_cast<int>(std::lround(scene.calibration.ir_lookup.sensors[3].reading().back())));
}

/// Each sensor in turn looks radially at the wall from distances that cross the end of its
/// reach, with the robot centre moving across the radius within which the simulator skips the
/// sensors' wall test: every reading is the table's at the distance.
TEST(KinematicSimulator, EverySensorReadsTheTableAcrossTheEdgeOfItsReach) {
  const Scene scene = noiseless_scene();
  const KinematicSimulator sim(scene);
  for (int i = 0; i < kIrSensorCount; ++i) {
    const IrMount& m = scene.robot.ir[i];
    const IrLookupTable& table = scene.calibration.ir_lookup.sensors[i];
    for (int k = 0; k <= 400; ++k) {
      // The axis points along 0.3 rad in the world, radially.
      const double d = (table.max_distance_m() + 0.02) * k / 400.0;
      const double sensor_radius = scene.arena.radius_m - d;
      const Pose2 pose =
          pose_with_sensor_at(m, sensor_radius * std::cos(0.3), sensor_radius * std::sin(0.3), 0.3);
      if (std::hypot(pose.x_m, pose.y_m) > scene.arena.radius_m - scene.robot.body_radius_m)
        continue;
      Rng rng(1, 0);
      ProximityReadings p{};
      sim.read_sensors(pose, rng, p);
      ASSERT_NEAR(p[i], table.reading_at(d), 0.5 + 1e-6) << "IR" << i << " at " << d << " m";
    }
  }
}

TEST(KinematicSimulator, RefusesAStartOutsideTheArena) {
  const Scene scene = noiseless_scene();
  const KinematicSimulator sim(scene);
  EXPECT_NO_THROW(sim.check_start({0.2, -0.2, 0.0}));
  EXPECT_THROW(sim.check_start({0.39, 0.0, 0.0}), InputError);
  EXPECT_THROW(sim.check_start({2.0, 2.0, 0.0}), InputError);
  EXPECT_THROW(sim.check_start({NAN, 0.0, 0.0}), InputError);
}

TEST(KinematicSimulator, SensorRefreshHoldsReadingsBetweenRefreshes) {
  Scene scene = load_scene(SceneFiles{});
  scene.fidelity.sensor_refresh_hz = 64.0;
  const KinematicSimulator sim(scene);
  std::vector<TraceRow> trace;
  sim.rollout({0.0, 0.0, 0.0}, 100, 3, 0, &trace);
  int changes = 0;
  for (std::size_t k = 1; k < trace.size(); ++k) changes += trace[k].ir != trace[k - 1].ir;
  // 64 refreshes in the first second, the one at t = 0 included; noise makes every one differ.
  EXPECT_EQ(changes, 63);
}

TEST(KinematicSimulator, HonoursTheCalibratedWheels) {
  Scene scene = noiseless_scene();
  scene.calibration.wheels = {true, 0.0200, 0.0210, 0.0540};
  scene.controller = std::make_shared<ConstantController>(WheelCommand{250, 250});
  const KinematicSimulator sim(scene);
  const Pose2 end = sim.rollout({0.0, 0.0, 0.0}, 150, 1, 0, nullptr);  // 1.5 s
  const double omega = 250 * 2.0 * M_PI / scene.calibration.motor.steps_per_revolution;
  const double v = (0.0200 + 0.0210) * omega / 2.0, w = (0.0210 - 0.0200) * omega / 0.0540;
  expect_on_arc(end, v, w, 1.5);
}

TEST(KinematicSimulator, LagsTheWheelsBehindTheirCommands) {
  Scene scene = noiseless_scene();
  const double tau = 0.05;
  scene.calibration.motor.lag_time_constant_s = tau;
  scene.controller = std::make_shared<ConstantController>(WheelCommand{300, 300});
  const KinematicSimulator sim(scene);
  std::vector<TraceRow> trace;
  sim.rollout({0.0, 0.0, 0.0}, 100, 1, 0, &trace);
  // Each 10 ms step the speed covers 1 - exp(-dt / tau) of its gap to the command, so after k
  // steps the robot has gone v dt sum_{j=1..k} (1 - q^j), q = exp(-dt / tau).
  const double v = 300 * 2.0 * M_PI / 1000.0 * scene.robot.wheel_radius_m, dt = 0.01,
               q = std::exp(-dt / tau);
  for (int k : {1, 5, 20, 100}) {
    const double expected = v * dt * (k - q * (1.0 - std::pow(q, k)) / (1.0 - q));
    EXPECT_NEAR(trace[k - 1].pose.x_m, expected, 1e-12) << k;
  }
  EXPECT_LT(trace[0].pose.x_m, 0.3 * v * dt);  // far behind the lag-free first step
}

TEST(KinematicSimulator, AMovingStartDrivesAtItsFirstCommandFromTheFirstStep) {
  Scene scene = noiseless_scene();
  scene.calibration.motor.lag_time_constant_s = 0.05;
  scene.controller = std::make_shared<ConstantController>(WheelCommand{300, 300});
  const KinematicSimulator sim(scene);
  StartPose moving{0.0, 0.0, 0.0};
  moving.moving = true;
  std::vector<TraceRow> trace;
  sim.rollout(moving, 100, 1, 0, &trace);
  const double v = 300 * 2.0 * M_PI / 1000.0 * scene.robot.wheel_radius_m, dt = 0.01;
  for (int k : {1, 5, 100}) EXPECT_NEAR(trace[k - 1].pose.x_m, v * dt * k, 1e-12) << k;
  // Side by side, the same.
  Pose2 out[3];
  sim.rollouts(moving, 100, 1, 0, 3, out);
  for (const Pose2& p : out) EXPECT_EQ(p.x_m, trace.back().pose.x_m);
}

/// rollouts() runs rollouts side by side; each must have exactly the bits rollout() gives for its
/// stream, for odd and even counts, in open space and at the wall, with a fault, a sensor refresh
/// rate, obstacles and lookup tables that are not evenly spaced (every path of a step).
TEST(KinematicSimulator, RolloutsSideBySideHaveTheBitsOfSingleRollouts) {
  std::vector<Scene> scenes(7, load_scene(SceneFiles{}));
  for (IrLookupTable& table : scenes[6].calibration.ir_lookup.sensors) {
    std::vector<double> d = table.distance_m();
    d[1] = 0.5 * (d[1] + d[2]);  // the table read by search, one lane at a time
    table = IrLookupTable(d, table.reading(), table.noise_amplitude(), "uneven");
    ASSERT_EQ(table.even_segments().segments, nullptr);
  }
  scenes[1].faults = parse_faults("left=0.4");
  scenes[2].fidelity.sensor_refresh_hz = 64.0;
  scenes[3] = load_scene({"", "", "", "raycast"});  // ray-cast sensors, and obstacles but the prism
  scenes[3].arena = load_arena(shipped_path("models/arena/arena_with_obstacles.urdf"));
  scenes[3].arena.obstacles.erase(scenes[3].arena.obstacles.begin() + 1);
  // Every kind of fault, with onsets during the rollouts (the wall is met after some 4 s).
  const std::string every_fault =
      "left=0.9@2,bias=right:+35@4.5,right=stuck@8,ir0=noisy:40@1,ir1=dead@3,ir2=stuck@5,"
      "ir6=noisy:15@6,ir7=stuck@0";
  scenes[4].faults = parse_faults(every_fault);
  scenes[5] = load_scene({"", "", "", "raycast"});  // and with a sensor refresh rate
  scenes[5].faults = parse_faults(every_fault);
  for (std::size_t s = 0; s < scenes.size(); ++s) {
    const KinematicSimulator sim(scenes[s]);
    // Eight lanes (two AVX2 registers of four) for 8, 9 and 11 where the CPU has them, then
    // pairs (SSE2), then one alone; the scalar path has no fused multiply-add, so one fused in
    // a lane path would show.
    for (int count : {1, 2, 3, 5, 8, 9, 11}) {
      std::vector<Pose2> together(static_cast<std::size_t>(count));
      const Pose2 start{0.2, -0.2, 0.8};
      sim.rollouts(start, 1000, 7, 3, count, together.data());  // 10 s: it meets the wall
      for (int i = 0; i < count; ++i) {
        const Pose2 alone = sim.rollout(start, 1000, 7, 3 + std::uint64_t(i), nullptr);
        EXPECT_EQ(std::memcmp(&alone, &together[std::size_t(i)], sizeof(Pose2)), 0)
            << "scene " << s << ", count " << count << ", rollout " << i;
        // The same rollout in a pair of lanes.
        Pose2 pair[2];
        sim.rollouts(start, 1000, 7, 3 + std::uint64_t(i), 2, pair);
        EXPECT_EQ(std::memcmp(&pair[0], &together[std::size_t(i)], sizeof(Pose2)), 0)
            << "scene " << s << ", count " << count << ", rollout " << i << " as a pair";
      }
      if (count > 1) EXPECT_NE(together[0].x_m, together[1].x_m);  // the streams differ
    }
  }
}

/// The same with faults and a start in the middle of a run (its run time shifts the onsets) that
/// is uncertain (each lane draws its own).
TEST(KinematicSimulator, FaultyRolloutsSideBySideFromARunTimeHaveTheBitsOfSingleRollouts) {
  Scene scene = load_scene(SceneFiles{});
  scene.faults = parse_faults("left=0.85@60,ir3=dead@52,ir4=noisy:20@51,right=stuck@57");
  const KinematicSimulator sim(scene);
  StartPose start({0.1, 0.1, 2.0}, 0.003, 0.05);
  start.t0_s = 50.0;
  start.moving = true;
  const int count = 9;
  std::vector<Pose2> together(count);
  sim.rollouts(start, 1200, 11, 0, count, together.data());
  for (int i = 0; i < count; ++i) {
    const Pose2 alone = sim.rollout(start, 1200, 11, std::uint64_t(i), nullptr);
    EXPECT_EQ(std::memcmp(&alone, &together[std::size_t(i)], sizeof(Pose2)), 0) << i;
  }
  StartPose from_zero = start;
  from_zero.t0_s = 0.0;  // the faults have not begun in the rollouts' 12 s
  Scene healthy = scene;
  healthy.faults = {};
  const Pose2 a = sim.rollout(from_zero, 1200, 11, 0, nullptr);
  const Pose2 b = KinematicSimulator(healthy).rollout(from_zero, 1200, 11, 0, nullptr);
  EXPECT_EQ(std::memcmp(&a, &b, sizeof(Pose2)), 0);
  EXPECT_NE(std::memcmp(&a, &together[0], sizeof(Pose2)), 0);
}

}  // namespace
}  // namespace foresight
