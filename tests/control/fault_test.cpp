#include "foresight/control/fault.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "control/fault_runtime.hpp"
#include "foresight/core/error.hpp"

namespace foresight {
namespace {

/// The effect of `text`'s faults once all of them have begun.
FaultEffect effect_of(const std::string& text) {
  const FaultSchedule schedule(parse_faults(text));
  return schedule.at_time(1e9);
}

TEST(Fault, ScalesTheLeftCommandAndRoundsAgain) {
  const FaultEffect e = effect_of("left=0.85");
  EXPECT_EQ(e.command({200, 200}), (WheelCommand{170, 200}));
  EXPECT_EQ(e.command({-462, 531}), (WheelCommand{-393, 531}));  // -392.7 -> -393
  EXPECT_EQ(e.command({10, 10}), (WheelCommand{9, 10}));         // 8.5 -> 9
  EXPECT_EQ(e.command({-10, 10}), (WheelCommand{-9, 10}));       // -8.5 -> -9
  EXPECT_EQ(FaultEffect{}.command({123, -77}), (WheelCommand{123, -77}));
  EXPECT_EQ(effect_of("right=0.5").command({200, 200}), (WheelCommand{200, 100}));
}

TEST(Fault, BiasesAddBeforeTheScaleAndCommandsStayWithinTheMotorsRange) {
  EXPECT_EQ(effect_of("bias=left:+50").command({200, 200}), (WheelCommand{250, 200}));
  EXPECT_EQ(effect_of("bias=right:-40").command({200, 200}), (WheelCommand{200, 160}));
  EXPECT_EQ(effect_of("bias=left:50,left=0.5").command({200, 0}), (WheelCommand{125, 0}));
  EXPECT_EQ(effect_of("bias=left:2000").command({-1000, 0}), (WheelCommand{1000, 0}));
  EXPECT_EQ(effect_of("right=2").command({0, -900}), (WheelCommand{0, -1000}));
  // Two scales of one wheel multiply, two biases add.
  EXPECT_EQ(effect_of("left=0.5,left=0.5").command({200, 200}), (WheelCommand{50, 200}));
  EXPECT_EQ(effect_of("bias=right:10,bias=right:15").command({0, 0}), (WheelCommand{0, 25}));
  // A stuck wheel does not change the command (the robot still gives it); it stops the motor.
  const FaultEffect stuck = effect_of("right=stuck");
  EXPECT_FALSE(stuck.changes_commands);
  EXPECT_TRUE(stuck.stops_a_wheel);
  EXPECT_FALSE(stuck.wheel_stuck[kLeftWheel]);
  EXPECT_TRUE(stuck.wheel_stuck[kRightWheel]);
  EXPECT_EQ(stuck.command({300, 300}), (WheelCommand{300, 300}));
}

TEST(Fault, ParsesEveryKindWithItsOnset) {
  EXPECT_TRUE(parse_faults("").healthy());
  EXPECT_TRUE(parse_faults("none").healthy());
  EXPECT_TRUE(parse_faults(std::vector<std::string>{}).healthy());
  const Faults f = parse_faults(
      "left=0.85@60,right=stuck@12.5s,bias=left:+50,bias=right:-7.5@3,ir3=dead@30,ir0=stuck@1,"
      "ir7=noisy:25@0.5");
  ASSERT_EQ(f.list.size(), 7u);
  EXPECT_EQ(f.list[0], (Fault{FaultKind::wheel_scale, kLeftWheel, 0.85, 60.0}));
  EXPECT_EQ(f.list[1], (Fault{FaultKind::wheel_stuck, kRightWheel, 0.0, 12.5}));
  EXPECT_EQ(f.list[2], (Fault{FaultKind::wheel_bias, kLeftWheel, 50.0, 0.0}));
  EXPECT_EQ(f.list[3], (Fault{FaultKind::wheel_bias, kRightWheel, -7.5, 3.0}));
  EXPECT_EQ(f.list[4], (Fault{FaultKind::ir_dead, 3, 0.0, 30.0}));
  EXPECT_EQ(f.list[5], (Fault{FaultKind::ir_stuck, 0, 0.0, 1.0}));
  EXPECT_EQ(f.list[6], (Fault{FaultKind::ir_noisy, 7, 25.0, 0.5}));
  // The old comma form, and several texts (a repeated --fault) as one list in order.
  const Faults both = parse_faults("left=0.9,right=0.8");
  ASSERT_EQ(both.list.size(), 2u);
  EXPECT_EQ(both.list[1], (Fault{FaultKind::wheel_scale, kRightWheel, 0.8, 0.0}));
  const Faults repeated =
      parse_faults(std::vector<std::string>{"left=0.85@60", "none", "ir3=dead@30"});
  ASSERT_EQ(repeated.list.size(), 2u);
  EXPECT_EQ(repeated.list[1].kind, FaultKind::ir_dead);
  // The text form reads back to the same faults.
  EXPECT_EQ(format_faults(f),
            "left=0.85@60,right=stuck@12.5,bias=left:+50,bias=right:-7.5@3,ir3=dead@30,"
            "ir0=stuck@1,ir7=noisy:25@0.5");
  EXPECT_EQ(parse_faults(format_faults(f)).list, f.list);
  EXPECT_EQ(format_faults(Faults{}), "none");
  const Faults odd = parse_faults("left=0.1234567890123@59.99");
  EXPECT_EQ(parse_faults(format_faults(odd)).list, odd.list);
}

TEST(Fault, RefusesBadTextsNamingTheField) {
  for (const char* bad : {"left",
                          "middle=0.5",
                          "left=abc",
                          "left=0.8x",
                          "left=-1",
                          "left=nan",
                          "left=2.01",
                          "left=inf",
                          "left= 0.8",
                          "left=0.85@",
                          "left=0.85@-1",
                          "left=0.85@nan",
                          "left=0.85@inf",
                          "left=0.85@60ss",
                          "left=0.85@60@70",
                          "left=0.85@1e400",
                          "left=stuckk",
                          "bias=left",
                          "bias=up:5",
                          "bias=left:",
                          "bias=left:2001",
                          "bias=left:++5",
                          "bias=left:x",
                          "ir8=dead",
                          "ir-1=dead",
                          "ir=dead",
                          "ir3",
                          "ir3=broken",
                          "ir3=noisy",
                          "ir3=noisy:",
                          "ir3=noisy:0",
                          "ir3=noisy:-5",
                          "ir3=noisy:5000",
                          "left=0.85,",
                          ",left=0.85",
                          "left=0.85,,right=0.9",
                          "LEFT=0.85"}) {
    try {
      parse_faults(std::string(bad));
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const FieldError& e) {
      EXPECT_EQ(e.field(), "fault") << bad;
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << bad;
    }
  }
  std::string many;
  for (int i = 0; i <= kMaxFaults; ++i) many += (i ? "," : "") + std::string("left=1");
  EXPECT_THROW(parse_faults(many), FieldError);
  Faults out_of_range;
  out_of_range.list.push_back({FaultKind::ir_dead, 8, 0.0, 0.0});
  EXPECT_THROW(validate(out_of_range), FieldError);
  EXPECT_THROW(FaultSchedule{out_of_range}, FieldError);
  out_of_range.list = {{FaultKind::wheel_scale, kLeftWheel, 0.5, -1.0}};
  EXPECT_THROW(validate(out_of_range), FieldError);
}

TEST(Fault, ASwarmsRobotsAreNamedInOrderAndAFaultBeyondThemIsRefused) {
  EXPECT_EQ(swarm_robot_name(0), "epuck1");
  EXPECT_EQ(swarm_robot_name(11), "epuck12");
  const Faults faults = parse_faults("left=0.9,epuck3:ir2=dead@5");
  EXPECT_EQ(faults.list[1].robot, 2);
  EXPECT_EQ(format_fault(faults.list[1]), "epuck3:ir2=dead@5");
  EXPECT_NO_THROW(require_fault_robots(faults, 3));
  EXPECT_NO_THROW(require_fault_robots(parse_faults("left=0.9"), 1));  // every robot: any count
  try {
    require_fault_robots(faults, 2);
    FAIL() << "a fault for epuck3 of 2 robots was taken";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "fault");
    EXPECT_NE(e.problem().find("'epuck3:ir2=dead@5' names epuck3"), std::string::npos)
        << e.problem();
    EXPECT_NE(e.problem().find("2 robots"), std::string::npos) << e.problem();
  }
  EXPECT_THROW(require_fault_robots(parse_faults("epuck2:left=0.9"), 1), FieldError);
}

TEST(Fault, TheScheduleComposesTheFaultsThatHaveBegun) {
  const FaultSchedule s(
      parse_faults("left=0.8@60,ir2=noisy:3@10,ir2=noisy:4@20,ir2=stuck@30,"
                   "ir2=dead@40,left=0.5@60,right=stuck@70"));
  EXPECT_FALSE(s.healthy());
  EXPECT_EQ(s.onsets_s(), (std::vector<double>{10, 20, 30, 40, 60, 70}));
  EXPECT_FALSE(s.at_time(9.99).changes_readings);
  EXPECT_EQ(s.at_time(10).ir[2], IrFaultMode::noisy);
  EXPECT_DOUBLE_EQ(s.at_time(10).ir_noise_sd[2], 3.0);
  EXPECT_DOUBLE_EQ(s.at_time(25).ir_noise_sd[2], 5.0);  // in quadrature
  EXPECT_EQ(s.at_time(30).ir[2], IrFaultMode::stuck);
  EXPECT_EQ(s.at_time(45).ir[2], IrFaultMode::dead);
  EXPECT_FALSE(s.at_time(59).changes_commands);
  EXPECT_DOUBLE_EQ(s.at_time(60).wheel_scale[kLeftWheel], 0.4);
  EXPECT_FALSE(s.at_time(60).stops_a_wheel);
  EXPECT_TRUE(s.at_time(70).wheel_stuck[kRightWheel]);
  EXPECT_TRUE(FaultSchedule(Faults{}).healthy());
}

TEST(Fault, AnOnsetIsARunTimeCountedInControlSteps) {
  EXPECT_EQ(FaultSchedule::onset_step(60.0, 50.0), 1000);  // (60 - 50) / 0.01 is not exact
  EXPECT_EQ(FaultSchedule::onset_step(60.0, 0.0), 6000);
  EXPECT_EQ(FaultSchedule::onset_step(0.0, 0.0), 0);
  EXPECT_EQ(FaultSchedule::onset_step(30.0, 45.0), 0);  // begun before the rollout
  EXPECT_EQ(FaultSchedule::onset_step(0.015, 0.0), 2);  // the first step at or after it
  EXPECT_EQ(FaultSchedule::onset_step(59.99, 0.0), 5999);
  EXPECT_EQ(FaultSchedule::onset_step(1e300, 0.0), std::numeric_limits<std::int64_t>::max());
  const FaultSchedule s(parse_faults("left=0.5@60,right=0.5@61"));
  FaultTimeline from_50(s, 50.0);
  EXPECT_FALSE(from_50.at(999).changes_commands);
  EXPECT_DOUBLE_EQ(from_50.at(1000).wheel_scale[kLeftWheel], 0.5);
  EXPECT_DOUBLE_EQ(from_50.at(1099).wheel_scale[kRightWheel], 1.0);
  EXPECT_DOUBLE_EQ(from_50.at(1100).wheel_scale[kRightWheel], 0.5);
  FaultTimeline from_65(s, 65.0);  // both have begun at its first step
  EXPECT_DOUBLE_EQ(from_65.at(0).wheel_scale[kRightWheel], 0.5);
  FaultTimeline skipping(s, 0.0);  // steps may jump past several onsets
  EXPECT_DOUBLE_EQ(skipping.at(7000).wheel_scale[kRightWheel], 0.5);
}

TEST(Fault, SensorFaultsReadDeadHeldOrNoisy) {
  const FaultEffect e = effect_of("ir0=dead,ir1=stuck,ir2=noisy:30");
  const ProximityReadings healthy{500, 600, 700, 800, 90, 91, 92, 93};
  const ProximityReadings before{10, 20, 30, 40, 50, 60, 70, 80};
  Rng rng(5, 9);
  ProximityReadings r = healthy;
  e.apply_to_readings(r, before, true, rng);
  EXPECT_EQ(r[0], kDeadIrReading);
  EXPECT_EQ(r[1], 20);  // held
  EXPECT_NE(r[2], 700);
  EXPECT_NEAR(r[2], 700, 30 * 6);
  for (int i = 3; i < kIrSensorCount; ++i) EXPECT_EQ(r[std::size_t(i)], healthy[std::size_t(i)]);
  // At the rollout's first refresh a stuck sensor keeps what it reads (there is nothing before).
  ProximityReadings first = healthy;
  e.apply_to_readings(first, before, false, rng);
  EXPECT_EQ(first[1], 600);
  // The noise: mean 0, the SD asked for, clamped to the ADC's range, from the stream given.
  double sum = 0.0, sum2 = 0.0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    ProximityReadings x = healthy;
    e.apply_to_readings(x, before, true, rng);
    sum += x[2] - 700;
    sum2 += (x[2] - 700.0) * (x[2] - 700.0);
  }
  EXPECT_NEAR(sum / n, 0.0, 3.0);               // 5 standard errors
  EXPECT_NEAR(std::sqrt(sum2 / n), 30.0, 2.0);  // about 6 standard errors of the SD
  const FaultEffect loud = effect_of("ir4=noisy:4000");
  for (int k = 0; k < 100; ++k) {
    ProximityReadings x = healthy;
    loud.apply_to_readings(x, before, true, rng);
    EXPECT_GE(x[4], 0);
    EXPECT_LE(x[4], kIrMaxReading);
  }
  Rng a(1, 2), b(1, 2);
  ProximityReadings ra = healthy, rb = healthy;
  e.apply_to_readings(ra, before, true, a);
  e.apply_to_readings(rb, before, true, b);
  EXPECT_EQ(ra, rb);
}

}  // namespace
}  // namespace foresight
