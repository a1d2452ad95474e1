// Rollout lanes (sim/lanes.hpp) and the two-lane arc (rollout/planar_motion.hpp): a lane's bits must
// not depend on whether it runs alone or beside another, whichever instructions compute them.
#include "core/lanes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "foresight/core/rng.hpp"
#include "rollout/planar_motion.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

using test::double_bits;

TEST(Lanes, TwoLanesHaveTheBitsOfEachLaneAlone) {
  Rng rng(7, 0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < 20000; ++k) {
    double x[2], y[2];
    for (int r = 0; r < 2; ++r) {
      x[r] = rng.uniform_symmetric(10.0);
      y[r] = k % 7 == 0 ? x[r] : rng.uniform_symmetric(10.0);  // ties for the comparisons
    }
    if (k % 97 == 0) x[k % 2] = nan;
    if (k % 89 == 0) y[0] = -0.0;
    const Lanes<2> a = Lanes<2>::of(x), b = Lanes<2>::of(y);
    for (int r = 0; r < 2; ++r) {
      const Lanes<1> p(x[r]), q(y[r]);
      const auto same = [&](Lanes<2> two, Lanes<1> one, const char* what) {
        ASSERT_EQ(double_bits(two[r]), double_bits(one[0]))
            << what << ", draw " << k << ", lane " << r;
      };
      same(a + b, p + q, "+");
      same(a - b, p - q, "-");
      same(a * b, p * q, "*");
      same(select(a < b, a, b), select(p < q, p, q), "select <");
      same(select(a > b, a, b), select(p > q, p, q), "select >");
      same(select(a <= b, b, a), select(p <= q, q, p), "select <=");
      same(root_minus_where_negative(a, b * b, a), root_minus_where_negative(p, q * q, p), "root");
      EXPECT_EQ((bits(not_less(a, b)) >> r) & 1, bits(not_less(p, q)));
      EXPECT_EQ((bits(a < b) >> r) & 1, bits(p < q));
    }
  }
}

TEST(Lanes, NotLessHoldsForNaNAndTheRootOnlyWhereNegative) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double c[2] = {nan, 1.0}, q[2] = {4.0, -1.0}, p[2] = {1.0, 1.0};
  EXPECT_EQ(bits(not_less(Lanes<2>::of(c), Lanes<2>(0.0))), 3);
  const Lanes<2> d = root_minus_where_negative(Lanes<2>::of(c), Lanes<2>::of(q), Lanes<2>::of(p));
  EXPECT_EQ(double_bits(d[0]), double_bits(0.0));
  EXPECT_EQ(double_bits(d[1]), double_bits(0.0));
  const double c2[2] = {-1.0, -3.0}, q2[2] = {4.0, 9.0};
  const Lanes<2> e = root_minus_where_negative(Lanes<2>::of(c2), Lanes<2>::of(q2), Lanes<2>::of(p));
  EXPECT_EQ(e[0], 1.0);
  EXPECT_EQ(e[1], 2.0);
}

/// Two lanes, one turning faster than the series covers (|w dt / 2| >= 0.025), across the
/// heading's wrap at pi: each lane has the bits of advance_arc alone, and the fast one follows
/// the exact circle.
TEST(PlanarLanes, TwoArcsHaveTheBitsOfEachAloneAndFollowTheCircle) {
  const double dt = 0.01, v[2] = {0.12, 0.05}, w[2] = {-1.3, 60.0};
  const Pose2 start{0.1, -0.05, 3.0};
  PlanarLanes<2> lanes(start);
  Pose2 alone[2] = {start, start};
  HeadingCosSin heading[2] = {heading_cos_sin(start.theta_rad), heading_cos_sin(start.theta_rad)};
  for (int k = 0; k < 300; ++k) {
    advance_arcs(lanes, Lanes<2>::of(v), Lanes<2>::of(w), dt);
    for (int r = 0; r < 2; ++r) {
      advance_arc(alone[r], heading[r], v[r], w[r], dt);
      const Pose2 p = lanes.pose(r);
      ASSERT_EQ(double_bits(p.x_m), double_bits(alone[r].x_m)) << "step " << k << ", lane " << r;
      ASSERT_EQ(double_bits(p.y_m), double_bits(alone[r].y_m)) << "step " << k << ", lane " << r;
      ASSERT_EQ(double_bits(p.theta_rad), double_bits(alone[r].theta_rad)) << "step " << k;
      ASSERT_EQ(double_bits(lanes.c[r]), double_bits(heading[r].c))
          << "step " << k << ", lane " << r;
      ASSERT_GT(p.theta_rad, -M_PI);
      ASSERT_LE(p.theta_rad, M_PI);
    }
  }
  // The exact arc: centre at start + (v / w) (-sin, cos) of the start heading.
  const double t = 300 * dt, radius = v[1] / w[1];
  const double cx = start.x_m - radius * std::sin(start.theta_rad);
  const double cy = start.y_m + radius * std::cos(start.theta_rad);
  const double theta = start.theta_rad + w[1] * t;
  const Pose2 fast = lanes.pose(1);
  EXPECT_NEAR(fast.x_m, cx + radius * std::sin(theta), 1e-12);
  EXPECT_NEAR(fast.y_m, cy - radius * std::cos(theta), 1e-12);
  EXPECT_NEAR(std::remainder(fast.theta_rad - theta, 2.0 * M_PI), 0.0, 1e-11);
  EXPECT_NEAR(lanes.c[1], std::cos(fast.theta_rad), 1e-12);
  EXPECT_NEAR(lanes.s[1], std::sin(fast.theta_rad), 1e-12);
}

}  // namespace
}  // namespace foresight
