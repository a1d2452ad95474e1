// The lookup table's sample in lanes (sensor/ir_lookup_lanes.hpp): each lane's reading and noise
// half-width are IrLookupTable::sample's for its distance, bit for bit, in one, two, four and
// eight (AVX2) lanes, before the table, inside it, at its entries and beyond it; and only an evenly
// spaced table offers its segments.
#include "sensor/ir_lookup_lanes.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "core/rng.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

using test::double_bits;

IrLookupTable table_from(double first_m, const std::vector<double>& step_m) {
  std::vector<double> d{first_m}, reading, noise;
  for (double s : step_m) d.push_back(d.back() + s);
  for (std::size_t k = 0; k < d.size(); ++k) {
    reading.push_back(3800.0 / (1.0 + 900.0 * d[k] * d[k]) + 0.37 * double(k));
    noise.push_back(2.0 + 0.11 * double(k * k));
  }
  return IrLookupTable(d, reading, noise, "test");
}

template <int N>
void lane_samples(const IrLookupTable::EvenSegments& table, const double* d, double* reading,
                  double* noise) {
  double ds[N];
  for (int r = 0; r < N; ++r) ds[r] = d[r];
  Lanes<N> mean, half_width;
  sample_lanes(table, Lanes<N>::of(ds), mean, half_width);
  for (int r = 0; r < N; ++r) reading[r] = mean[r], noise[r] = half_width[r];
}
#if FORESIGHT_HAS_AVX2_LANES
__attribute__((target("avx2"), flatten)) void four_lane_samples(
    const IrLookupTable::EvenSegments& table, const double* d, double* reading, double* noise) {
  lane_samples<4>(table, d, reading, noise);
}
__attribute__((target("avx2"), flatten)) void eight_lane_samples(
    const IrLookupTable::EvenSegments& table, const double* d, double* reading, double* noise) {
  lane_samples<8>(table, d, reading, noise);
}
#endif

TEST(IrLookupLanes, EachLaneSamplesWhatTheTableDoes) {
  const IrLookupTable table = table_from(0.005, std::vector<double>(24, 0.005));
  const IrLookupTable::EvenSegments even = table.even_segments();
  ASSERT_NE(even.segments, nullptr);
  Rng rng(5, 0);
  for (int draw = 0; draw < 20000; ++draw) {
    double d[8];
    for (int r = 0; r < 8; ++r) {
      const double u = rng.uniform01();
      // Anywhere from before the first entry to beyond the last, or exactly on an entry.
      d[r] = u < 0.2 ? 0.005 * double(int(rng.uniform01() * 27)) : rng.uniform01() * 0.15 - 0.01;
    }
    if (draw % 101 == 0) d[draw % 8] = std::numeric_limits<double>::quiet_NaN();
    double reading[8], noise[8];
    const auto expect = [&](int lanes, const char* what) {
      for (int r = 0; r < lanes; ++r) {
        double want_reading, want_noise;
        table.sample(d[r], want_reading, want_noise);
        ASSERT_EQ(double_bits(reading[r]), double_bits(want_reading))
            << what << ", d " << d[r] << ", lane " << r;
        ASSERT_EQ(double_bits(noise[r]), double_bits(want_noise)) << what << ", d " << d[r];
      }
    };
    lane_samples<1>(even, d, reading, noise);
    expect(1, "one lane");
    lane_samples<2>(even, d, reading, noise);
    expect(2, "two lanes");
#if FORESIGHT_HAS_AVX2_LANES
    if (cpu_has_avx2()) {
      four_lane_samples(even, d, reading, noise);
      expect(4, "four lanes");
      eight_lane_samples(even, d, reading, noise);
      expect(8, "eight lanes");
    }
#endif
  }
}

TEST(IrLookupLanes, OnlyAnEvenlySpacedTableHasSegments) {
  EXPECT_NE(table_from(0.0, {0.01, 0.01, 0.01}).even_segments().segments, nullptr);
  EXPECT_EQ(table_from(0.0, {0.01, 0.02, 0.01}).even_segments().segments, nullptr);
}

}  // namespace
}  // namespace foresight
