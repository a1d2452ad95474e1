#include "foresight/control/controller.hpp"

#include <gtest/gtest.h>
namespace foresight {
namespace {

ProximityReadings open_space() { return {70, 70, 70, 70, 70, 70, 70, 70}; }

TEST(Controller, DrivesStraightInOpenSpace) {
  const ObstacleAvoidanceController c;
  EXPECT_EQ(c.step(open_space()), (WheelCommand{200, 200}));
}

TEST(Controller, ReadingsAtTheThresholdAreIgnoredAndAboveCount) {
  const ObstacleAvoidanceController c;
  ProximityReadings p = open_space();
  p[0] = 300;
  EXPECT_EQ(c.step(p), (WheelCommand{200, 200}));
  p[0] = 301;
  // left: 200 - 2.2 * 301 = -462.2 -> -462; right: 200 + 1.1 * 301 = 531.1 -> 531
  EXPECT_EQ(c.step(p), (WheelCommand{-462, 531}));
}

TEST(Controller, WeightsAreMirroredForTheRightWheel) {
  const ObstacleAvoidanceController c;
  for (int i = 0; i < kIrSensorCount; ++i) {
    ProximityReadings p = open_space(), q = open_space();
    p[i] = 400;
    q[kIrSensorCount - 1 - i] = 400;
    const WheelCommand a = c.step(p), b = c.step(q);
    EXPECT_EQ(a.left_steps_s, b.right_steps_s) << "sensor " << i;
    EXPECT_EQ(a.right_steps_s, b.left_steps_s) << "sensor " << i;
    EXPECT_EQ(a.left_steps_s,
              round_half_away_from_zero(200 + ObstacleAvoidanceController::kLeftWeights[i] * 400));
  }
}

TEST(Controller, SumsAllSensorsAboveThreshold) {
  const ObstacleAvoidanceController c;
  ProximityReadings p = open_space();
  p[5] = 400;  // WL 0.1, WR 0.0 (WR[5] = WL[2] = -0.3)
  p[6] = 500;  // WL 0.7, WR[6] = WL[1] = -1.4
  // left = 200 + 40 + 350 = 590; right = 200 - 120 - 700 = -620
  EXPECT_EQ(c.step(p), (WheelCommand{590, -620}));
}

TEST(Controller, ClampsToTheMotorRange) {
  const ObstacleAvoidanceController c;
  ProximityReadings p = open_space();
  p[0] = 4095;
  p[1] = 4095;
  const WheelCommand w = c.step(p);
  EXPECT_EQ(w.left_steps_s, -1000);
  EXPECT_EQ(w.right_steps_s, 1000);
}

TEST(Controller, RoundsHalfAwayFromZero) {
  EXPECT_EQ(round_half_away_from_zero(2.5), 3);
  EXPECT_EQ(round_half_away_from_zero(-2.5), -3);
  EXPECT_EQ(round_half_away_from_zero(2.4999), 2);
  EXPECT_EQ(round_half_away_from_zero(-0.5), -1);
  EXPECT_EQ(round_half_away_from_zero(0.49), 0);
  // Through the law: 200 + 0.1 * 305 = 230.5 -> 231 (banker's rounding would give 230).
  const ObstacleAvoidanceController c;
  ProximityReadings p = open_space();
  p[5] = 305;
  EXPECT_EQ(c.step(p).left_steps_s, 231);
  // 200 - 0.3 * 2335 = -500.5 -> -501 (left, sensor 2).
  p = open_space();
  p[2] = 2335;
  EXPECT_EQ(c.step(p).left_steps_s, -501);
}

}  // namespace
}  // namespace foresight
