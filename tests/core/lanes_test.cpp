// Rollout lanes (core/lanes.hpp) and the two-lane arc (rollout/planar_motion.hpp): a lane's bits
// must not depend on whether it runs alone or beside others, whichever instructions compute
// them (SSE2 for two lanes, AVX2 for four and eight).
#include "core/lanes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/rng.hpp"
#include "rollout/planar_motion.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

using test::double_bits;

/// Every operation of N lanes on lanes x and y: results[j][r] is operation j's lane r, and
/// masks[j] the bits of comparison j.
constexpr int kOperations = 12, kComparisons = 5;
template <int N>
void operations(const double* x, const double* y, double (*results)[N], int* masks) {
  using L = Lanes<N>;
  double xs[N], ys[N];
  for (int r = 0; r < N; ++r) xs[r] = x[r], ys[r] = y[r];
  const L a = L::of(xs), b = L::of(ys);
  const L out[kOperations] = {a + b, a - b, a * b, select(a < b, a, b), select(a > b, a, b),
                              select(a <= b, b, a), select(a >= b, b, a), minimum(a, b),
                              maximum(a, b),
                              // maximum and minimum take a NaN to a bound: truncate's
                              // argument must be a number
                              truncate(minimum(maximum(a, L(-10.0)), L(10.0)) * L(1e6)),
                              root_minus_where_negative(a, b * b, a), select(not_less(a, b), a, b)};
  for (int j = 0; j < kOperations; ++j)
    for (int r = 0; r < N; ++r) results[j][r] = out[j][r];
  const int m[kComparisons] = {bits(a < b), bits(a > b), bits(a <= b), bits(a >= b),
                               bits(not_less(a, b))};
  for (int j = 0; j < kComparisons; ++j) masks[j] = m[j];
}
#if FORESIGHT_HAS_AVX2_LANES
__attribute__((target("avx2"), flatten)) void four_lane_operations(const double* x, const double* y,
                                                                   double (*results)[4],
                                                                   int* masks) {
  operations<4>(x, y, results, masks);
}
__attribute__((target("avx2"), flatten)) void eight_lane_operations(const double* x,
                                                                    const double* y,
                                                                    double (*results)[8],
                                                                    int* masks) {
  operations<8>(x, y, results, masks);
}
#endif

/// N lanes of draws (NaNs, ties, signed zeros among them) against each lane alone.
template <int N, class Run>
void expect_lanes_have_the_bits_of_each_alone(Run run) {
  Rng rng(7, N);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < 20000; ++k) {
    double x[N], y[N];
    for (int r = 0; r < N; ++r) {
      x[r] = rng.uniform_symmetric(10.0);
      y[r] = k % 7 == r ? x[r] : rng.uniform_symmetric(10.0);  // ties for the comparisons
    }
    if (k % 97 == 0) x[k % N] = nan;
    if (k % 89 == 0) y[0] = -0.0;
    if (k % 83 == 0) x[N - 1] = 0.0;
    double together[kOperations][N];
    int masks[kComparisons];
    run(x, y, together, masks);
    for (int r = 0; r < N; ++r) {
      double alone[kOperations][1];
      int alone_masks[kComparisons];
      operations<1>(x + r, y + r, alone, alone_masks);
      for (int j = 0; j < kOperations; ++j) {
        ASSERT_EQ(double_bits(together[j][r]), double_bits(alone[j][0]))
            << N << " lanes, operation " << j << ", draw " << k << ", lane " << r;
      }
      for (int j = 0; j < kComparisons; ++j)
        ASSERT_EQ((masks[j] >> r) & 1, alone_masks[j]) << N << " lanes, comparison " << j;
    }
  }
}

TEST(Lanes, TwoLanesHaveTheBitsOfEachLaneAlone) {
  expect_lanes_have_the_bits_of_each_alone<2>([](const double* x, const double* y, double(*out)[2],
                                                 int* masks) { operations<2>(x, y, out, masks); });
}

TEST(Lanes, FourAndEightAvx2LanesHaveTheBitsOfEachLaneAlone) {
#if FORESIGHT_HAS_AVX2_LANES
  if (!cpu_has_avx2()) GTEST_SKIP() << "this CPU has no AVX2";
  expect_lanes_have_the_bits_of_each_alone<4>(four_lane_operations);
  expect_lanes_have_the_bits_of_each_alone<8>(eight_lane_operations);
#else
  GTEST_SKIP() << "no AVX2 lanes in this build";
#endif
}

/// Rows k of a table of rows of four, lane by lane.
template <int N>
void table_rows(const double* table, const double* k, double (*column)[N]) {
  double ks[N];
  for (int r = 0; r < N; ++r) ks[r] = k[r];
  Lanes<N> out[4];
  table_row4(table, Lanes<N>::of(ks), out);
  for (int j = 0; j < 4; ++j)
    for (int r = 0; r < N; ++r) column[j][r] = out[j][r];
}
#if FORESIGHT_HAS_AVX2_LANES
__attribute__((target("avx2"), flatten)) void four_table_rows(const double* table, const double* k,
                                                              double (*column)[4]) {
  table_rows<4>(table, k, column);
}
__attribute__((target("avx2"), flatten)) void eight_table_rows(const double* table, const double* k,
                                                               double (*column)[8]) {
  table_rows<8>(table, k, column);
}
#endif

TEST(Lanes, TableRowsAreEachLanesRow) {
  constexpr int kRows = 13;
  double table[4 * kRows];
  for (int i = 0; i < 4 * kRows; ++i) table[i] = 0.5 * i - 3.0;
  Rng rng(2, 0);
  for (int draw = 0; draw < 500; ++draw) {
    double k[8];
    for (double& x : k) x = double(int(rng.uniform01() * kRows));
    const auto expect_rows = [&](auto column, int lanes, const char* what) {
      for (int j = 0; j < 4; ++j)
        for (int r = 0; r < lanes; ++r)
          ASSERT_EQ(column[j][r], table[4 * int(k[r]) + j]) << what << ", draw " << draw;
    };
    double one[4][1], two[4][2];
    table_rows<1>(table, k, one);
    expect_rows(one, 1, "one lane");
    table_rows<2>(table, k, two);
    expect_rows(two, 2, "two lanes");
#if FORESIGHT_HAS_AVX2_LANES
    if (cpu_has_avx2()) {
      double four[4][4];
      four_table_rows(table, k, four);
      expect_rows(four, 4, "four lanes");
      double eight[4][8];
      eight_table_rows(table, k, eight);
      expect_rows(eight, 8, "eight lanes");
    }
#endif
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
