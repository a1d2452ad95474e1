// The obstacle-avoidance controller in lanes (control/braitenberg_lanes.hpp): each lane's
// commands are exactly ObstacleAvoidanceController::step's for its readings, in one, two, four
// and eight (AVX2) lanes, through the threshold, the clamp and the rounding's ties.
#include "control/braitenberg_lanes.hpp"

#include <gtest/gtest.h>

#include "core/rng.hpp"

namespace foresight {
namespace {

/// The commands of N lanes: readings p[r] for lane r, the commands into left[r] and right[r].
template <int N>
void lane_commands(const ProximityReadings* p, double* left, double* right) {
  std::array<Lanes<N>, kIrSensorCount> readings;
  for (int i = 0; i < kIrSensorCount; ++i) {
    double x[N];
    for (int r = 0; r < N; ++r) x[r] = p[r][i];
    readings[i] = Lanes<N>::of(x);
  }
  Lanes<N> l, r;
  obstacle_avoidance_commands(readings, l, r);
  for (int lane = 0; lane < N; ++lane) left[lane] = l[lane], right[lane] = r[lane];
}
#if FORESIGHT_HAS_AVX2_LANES
__attribute__((target("avx2"), flatten)) void four_lane_commands(const ProximityReadings* p,
                                                                 double* left, double* right) {
  lane_commands<4>(p, left, right);
}
__attribute__((target("avx2"), flatten)) void eight_lane_commands(const ProximityReadings* p,
                                                                  double* left, double* right) {
  lane_commands<8>(p, left, right);
}
#endif

TEST(BraitenbergLanes, EachLaneCommandsWhatTheControllerDoes) {
  const ObstacleAvoidanceController controller;
  Rng rng(9, 0);
  int ties = 0, clamped = 0;
  for (int draw = 0; draw < 20000; ++draw) {
    ProximityReadings p[8];
    for (ProximityReadings& lane : p) {
      for (int& x : lane) {
        // Around the threshold, anywhere, and at the top (the sums reach the clamp).
        const double u = rng.uniform01();
        x = u < 0.3   ? 295 + int(rng.uniform01() * 11)
            : u < 0.9 ? int(rng.uniform01() * 4096)
                      : 4095;
      }
    }
    double left[8], right[8];
    const auto expect = [&](int lanes, const char* what) {
      for (int r = 0; r < lanes; ++r) {
        const WheelCommand c = controller.step(p[r]);
        ASSERT_EQ(left[r], double(c.left_steps_s)) << what << ", draw " << draw << ", lane " << r;
        ASSERT_EQ(right[r], double(c.right_steps_s)) << what << ", draw " << draw;
      }
    };
    lane_commands<1>(p, left, right);
    expect(1, "one lane");
    lane_commands<2>(p, left, right);
    expect(2, "two lanes");
#if FORESIGHT_HAS_AVX2_LANES
    if (cpu_has_avx2()) {
      four_lane_commands(p, left, right);
      expect(4, "four lanes");
      eight_lane_commands(p, left, right);
      expect(8, "eight lanes");
    }
#endif
    const WheelCommand c = controller.step(p[0]);
    clamped += std::abs(c.left_steps_s) == kMaxWheelCommandStepsS;
    // A sum ending in .5 (e.g. 0.1 x 305) is a tie the rounding takes away from zero.
    double sum = ObstacleAvoidanceController::kBaseSteps;
    for (int i = 0; i < kIrSensorCount; ++i)
      if (p[0][i] > ObstacleAvoidanceController::kThreshold)
        sum += ObstacleAvoidanceController::kLeftWeights[i] * p[0][i];
    ties += std::abs(sum - std::trunc(sum)) == 0.5;
  }
  EXPECT_GT(ties, 10);
  EXPECT_GT(clamped, 100);
}

TEST(BraitenbergLanes, RoundsHalfAwayFromZeroInEveryLane) {
  const double x[2] = {2.5, -2.5}, y[2] = {-0.4999, 999.5};
  const Lanes<2> a = round_half_away_from_zero(Lanes<2>::of(x));
  const Lanes<2> b = round_half_away_from_zero(Lanes<2>::of(y));
  EXPECT_EQ(a[0], 3.0);
  EXPECT_EQ(a[1], -3.0);
  EXPECT_EQ(b[0], 0.0);
  EXPECT_FALSE(std::signbit(b[0]));  // as the integer 0 the controller gives
  EXPECT_EQ(b[1], 1000.0);
}

}  // namespace
}  // namespace foresight
