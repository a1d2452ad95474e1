// Faults with onsets in every simulator (foresight/control/fault.hpp): before its onset a faulty
// rollout has the healthy rollout's bits, after it the fault does what it says, a start's run
// time shifts the onsets, and the results do not depend on the threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "foresight/control/fault.hpp"
#include "foresight/predict/predictor.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "rollout/planar_motion.hpp"
#include "sim/bullet/bullet_test_support.hpp"

namespace foresight {
namespace {
namespace fault_simulation {

constexpr std::int64_t kOnsetStep = 300;  // faults "@3": 3 s after a start at run time 0
const Pose2 kMiddle{0.0, 0.0, 0.5};       // 5 s from here the robot is far from the wall

Scene scene_with(const std::string& fidelity, const std::string& faults) {
  Scene s = test::scene_with_ray_model(fidelity);
  s.faults = parse_faults(faults);
  return s;
}

std::vector<TraceRow> trace_of(const Scene& scene, std::int64_t steps, std::uint64_t stream = 0,
                               const StartPose& start = kMiddle) {
  std::vector<TraceRow> trace;
  make_simulator(scene)->rollout(start, steps, 7, stream, &trace);
  return trace;
}

bool same_row(const TraceRow& a, const TraceRow& b) {
  return a.step == b.step && std::memcmp(&a.pose, &b.pose, sizeof(Pose2)) == 0 && a.ir == b.ir &&
         a.command == b.command;
}

/// Where a wheel touches the floor, for the robot centre at `pose` (left: +y of the robot).
std::array<double, 2> wheel_point(const Pose2& pose, double separation_m, int wheel) {
  const double side = wheel == kLeftWheel ? 0.5 * separation_m : -0.5 * separation_m;
  return {pose.x_m - std::sin(pose.theta_rad) * side, pose.y_m + std::cos(pose.theta_rad) * side};
}

class EveryFidelity : public ::testing::TestWithParam<const char*> {};

TEST_P(EveryFidelity, AFaultLeavesTheHealthyBitsBeforeItsOnsetAndChangesTheTraceAfter) {
  const Scene healthy = scene_with(GetParam(), "");
  const std::vector<TraceRow> h = trace_of(healthy, 450);
  for (const char* fault : {"left=0.85@3", "right=stuck@3", "bias=left:+50@3", "ir0=dead@3",
                            "ir0=stuck@3", "ir0=noisy:10@3"}) {
    const std::vector<TraceRow> f = trace_of(scene_with(GetParam(), fault), 450);
    ASSERT_EQ(f.size(), h.size());
    for (std::int64_t k = 0; k < kOnsetStep; ++k)
      ASSERT_TRUE(same_row(f[std::size_t(k)], h[std::size_t(k)])) << fault << ", step " << k;
    bool differs = false;
    for (std::size_t k = kOnsetStep; k < f.size(); ++k) differs = differs || !same_row(f[k], h[k]);
    EXPECT_TRUE(differs) << fault;
  }
}

TEST_P(EveryFidelity, WheelFaultsChangeTheCommandsFromTheOnsetStep) {
  const std::vector<TraceRow> h = trace_of(scene_with(GetParam(), ""), 320);
  const std::vector<TraceRow> scaled = trace_of(scene_with(GetParam(), "left=0.85@3"), 320);
  const std::vector<TraceRow> biased = trace_of(scene_with(GetParam(), "bias=right:-40@3"), 320);
  // At the onset step the robot is where the healthy one is and reads what it reads.
  const TraceRow &hk = h[kOnsetStep], &sk = scaled[kOnsetStep], &bk = biased[kOnsetStep];
  EXPECT_EQ(sk.ir, hk.ir);
  EXPECT_EQ(sk.command.left_steps_s, round_half_away_from_zero(hk.command.left_steps_s * 0.85));
  EXPECT_EQ(sk.command.right_steps_s, hk.command.right_steps_s);
  EXPECT_EQ(bk.command.left_steps_s, hk.command.left_steps_s);
  EXPECT_EQ(bk.command.right_steps_s, hk.command.right_steps_s - 40);
  EXPECT_NE(hk.command.left_steps_s, 0);  // so that the scale shows
}

TEST_P(EveryFidelity, DeadAndStuckSensorsReadTheirValuesFromTheOnset) {
  const std::vector<TraceRow> h = trace_of(scene_with(GetParam(), ""), 450);
  const std::vector<TraceRow> dead = trace_of(scene_with(GetParam(), "ir3=dead@3"), 450);
  const std::vector<TraceRow> stuck = trace_of(scene_with(GetParam(), "ir5=stuck@3"), 450);
  const int held = stuck[kOnsetStep - 1].ir[5];
  bool healthy_varies = false;
  for (std::size_t k = kOnsetStep; k < dead.size(); ++k) {
    EXPECT_EQ(dead[k].ir[3], kDeadIrReading) << k;
    EXPECT_EQ(stuck[k].ir[5], held) << k;
    healthy_varies = healthy_varies || h[k].ir[5] != held;
  }
  EXPECT_TRUE(healthy_varies);  // the healthy sensor's reading does change
  EXPECT_NE(h[kOnsetStep].ir[3], kDeadIrReading);
}

TEST_P(EveryFidelity, AStuckWheelDoesNotTurn) {
  const Scene scene = scene_with(GetParam(), "left=stuck@3");
  const std::vector<TraceRow> t = trace_of(scene, 500);
  const double b = effective_wheels(scene.robot, scene.calibration).separation_m;
  // Turning about a wheel that does not turn, the robot keeps that wheel's point on the floor.
  const auto pivot = wheel_point(t[kOnsetStep].pose, b, kLeftWheel);
  const bool rigid_body = scene.fidelity.dynamics == Dynamics::rigid_body;
  double moved = 0.0;
  for (std::size_t k = kOnsetStep; k < t.size(); ++k) {
    const auto p = wheel_point(t[k].pose, b, kLeftWheel);
    moved = std::max(moved, std::hypot(p[0] - pivot[0], p[1] - pivot[1]));
  }
  // Kinematics: exactly (rounding); rigid bodies roll the braked wheel a little on its contact.
  EXPECT_LT(moved, rigid_body ? 2e-3 : 1e-9);
  const Pose2 &a = t[kOnsetStep].pose, &e = t.back().pose;
  EXPECT_GT(std::abs(wrap_angle(e.theta_rad - a.theta_rad)), 0.5);  // it spun about the wheel
}

TEST_P(EveryFidelity, ANoisySensorAddsNoiseOfItsSdFromItsOwnStream) {
  const Scene healthy = scene_with(GetParam(), ""),
              noisy = scene_with(GetParam(), "ir0=noisy:10@3");
  const bool dynamic = std::string(GetParam()) == "dynamic";
  const int n = dynamic ? 50 : 100;  // the rigid bodies' rollouts take longer
  double sum2 = 0.0;
  for (int s = 0; s < n; ++s) {
    const std::vector<TraceRow> h = trace_of(healthy, kOnsetStep + 10, std::uint64_t(s));
    const std::vector<TraceRow> f = trace_of(noisy, kOnsetStep + 10, std::uint64_t(s));
    // The robot's other draws are the healthy robot's: the other sensors read what it reads
    // and, as its controller ignores readings below 300 (the middle of the arena), it drives
    // as it does, bit for bit.
    for (std::size_t k = kOnsetStep; k < f.size(); ++k) {
      for (int i = 1; i < kIrSensorCount; ++i)
        ASSERT_EQ(f[k].ir[std::size_t(i)], h[k].ir[std::size_t(i)]) << s << ", step " << k;
      ASSERT_LT(f[k].ir[0], 300);
      ASSERT_EQ(std::memcmp(&f[k].pose, &h[k].pose, sizeof(Pose2)), 0) << s << ", step " << k;
    }
    const int d = f[kOnsetStep].ir[0] - h[kOnsetStep].ir[0];
    sum2 += double(d) * double(d);
  }
  // Within 4 standard errors of the SD (0.7 for 100 draws, 1 for 50).
  EXPECT_NEAR(std::sqrt(sum2 / n), 10.0, dynamic ? 4.0 : 3.0);
}

TEST_P(EveryFidelity, TheStartsRunTimeShiftsTheOnsets) {
  const Scene at_run_time = scene_with(GetParam(), "left=0.85@60,ir2=dead@52.5,right=stuck@54");
  const Scene from_zero = scene_with(GetParam(), "left=0.85@10,ir2=dead@2.5,right=stuck@4");
  StartPose mid_run = kMiddle;
  mid_run.t0_s = 50.0;
  const std::vector<TraceRow> a = trace_of(at_run_time, 1050, 3, mid_run);
  const std::vector<TraceRow> b = trace_of(from_zero, 1050, 3);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_TRUE(same_row(a[k], b[k])) << k;
  EXPECT_EQ(a[260].ir[2], kDeadIrReading);
  EXPECT_NE(a[240].ir[2], kDeadIrReading);
}

TEST_P(EveryFidelity, FaultyPredictionsHaveTheSameBitsWhateverTheThreads) {
  const Scene scene = scene_with(
      GetParam(), "left=0.9@1,bias=right:25@1.5,ir1=noisy:30@0.5,ir6=stuck@2,ir7=dead@2.5");
  const auto sim = make_simulator(scene);
  const bool dynamic = std::string(GetParam()) == "dynamic";
  PredictionRequest r;
  r.start = {0.2, -0.2, M_PI / 4};
  r.horizon_s = dynamic ? 4.0 : 10.0;
  r.samples = dynamic ? 3 : 11;
  r.start_position_sd_m = 0.002;
  r.t0_s = 0.5;
  const auto [one, two] = test::predict_on_one_and_two_threads(*sim, r);
  test::expect_same_endpoint_bits(one, two, GetParam());
  const Prediction healthy = predict(*make_simulator(scene_with(GetParam(), "")), r);
  EXPECT_NE(healthy.endpoints[0].x_m, one.endpoints[0].x_m);
}

INSTANTIATE_TEST_SUITE_P(Fidelities, EveryFidelity,
                         ::testing::Values("minimal", "raycast", "dynamic"));

}  // namespace fault_simulation
}  // namespace
}  // namespace foresight
