// N rollouts' generators side by side (core/rng_lanes.hpp): lane r draws exactly what its Rng
// draws alone, in SSE2 (two lanes) and AVX2 (four and eight), and a lane taken out and put back
// goes on where it was.
#include "core/rng_lanes.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <utility>

#include "support/test_support.hpp"

namespace foresight {
namespace {

using test::double_bits;

constexpr int kDraws = 2000;

/// kDraws symmetric pairs from N lanes of streams 10 .. 10 + N - 1 of seed 4, the lanes' draws
/// into a[k][r] and b[k][r]; after draw 700, lanes 0 and N - 1 draw one pair alone (taken out
/// and put back).
template <std::size_t... R>
std::array<Rng, sizeof...(R)> streams(std::index_sequence<R...>) {
  return {Rng(4, 10 + R)...};
}
template <int N>
void lane_pairs(double (*a)[N], double (*b)[N]) {
  RngLanes<N> lanes(streams(std::make_index_sequence<N>()));
  for (int k = 0; k < kDraws; ++k) {
    Lanes<N> x, y;
    lanes.symmetric_pair(x, y);
    for (int r = 0; r < N; ++r) a[k][r] = x[r], b[k][r] = y[r];
    if (k == 700) {
      for (int r = 0; r<N; r += N> 1 ? N - 1 : 1) {  // lanes 0 and N - 1
        Rng alone = lanes.lane(r);
        double u, v;
        alone.symmetric_pair(u, v);
        lanes.set_lane(r, alone);
      }
    }
  }
}
#if FORESIGHT_HAS_AVX2_LANES
__attribute__((target("avx2"), flatten)) void four_lane_pairs(double (*a)[4], double (*b)[4]) {
  lane_pairs<4>(a, b);
}
__attribute__((target("avx2"), flatten)) void eight_lane_pairs(double (*a)[8], double (*b)[8]) {
  lane_pairs<8>(a, b);
}
#endif

template <int N>
void expect_each_lane_draws_its_stream(const double (*a)[N], const double (*b)[N]) {
  for (int r = 0; r < N; ++r) {
    Rng alone(4, 10 + std::uint64_t(r));
    for (int k = 0; k < kDraws; ++k) {
      double u, v;
      alone.symmetric_pair(u, v);
      ASSERT_EQ(double_bits(a[k][r]), double_bits(u))
          << N << " lanes, draw " << k << ", lane " << r;
      ASSERT_EQ(double_bits(b[k][r]), double_bits(v))
          << N << " lanes, draw " << k << ", lane " << r;
      if (k == 700 && (r == 0 || r == N - 1)) alone.symmetric_pair(u, v);  // the one alone
    }
  }
}

TEST(RngLanes, EachLaneDrawsWhatItsGeneratorDrawsAlone) {
  static double a1[kDraws][1], b1[kDraws][1], a2[kDraws][2], b2[kDraws][2];
  lane_pairs<1>(a1, b1);
  expect_each_lane_draws_its_stream<1>(a1, b1);
  lane_pairs<2>(a2, b2);
  expect_each_lane_draws_its_stream<2>(a2, b2);
#if FORESIGHT_HAS_AVX2_LANES
  if (cpu_has_avx2()) {
    static double a4[kDraws][4], b4[kDraws][4];
    four_lane_pairs(a4, b4);
    expect_each_lane_draws_its_stream<4>(a4, b4);
    static double a8[kDraws][8], b8[kDraws][8];
    eight_lane_pairs(a8, b8);
    expect_each_lane_draws_its_stream<8>(a8, b8);
  }
#endif
  // The lanes are different streams.
  EXPECT_NE(a2[0][0], a2[0][1]);
}

}  // namespace
}  // namespace foresight
