#include "foresight/calibrate/ir_sweep.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "foresight/core/error.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

std::string sample_sweep() { return test::repo_path("data/sample/ir_sweep.csv"); }

TEST(IrLookupTable, InterpolatesLinearlyAndHoldsItsEnds) {
  const IrLookupTable t({0.01, 0.02, 0.04}, {1000, 500, 100}, {10, 5, 1}, "test");
  EXPECT_DOUBLE_EQ(t.reading_at(0.0), 1000);
  EXPECT_DOUBLE_EQ(t.reading_at(0.01), 1000);
  EXPECT_DOUBLE_EQ(t.reading_at(0.015), 750);
  EXPECT_DOUBLE_EQ(t.reading_at(0.03), 300);
  EXPECT_DOUBLE_EQ(t.reading_at(0.5), 100);
  EXPECT_DOUBLE_EQ(t.noise_at(0.03), 3);
  // An evenly spaced table takes the O(1) path; it must agree with the search.
  const IrLookupTable u({0.0, 0.01, 0.02, 0.03}, {900, 600, 300, 0}, {0, 0, 0, 0}, "test");
  for (double d = 0.0; d < 0.035; d += 0.0007)
    EXPECT_NEAR(u.reading_at(d), std::max(0.0, 900 - 30000 * d), 1e-9);
}

TEST(IrLookupTable, RefusesBadTables) {
  EXPECT_THROW(IrLookupTable({0.01}, {1}, {1}, "t"), InputError);
  EXPECT_THROW(IrLookupTable({0.02, 0.01}, {1, 2}, {1, 1}, "t"), InputError);
  EXPECT_THROW(IrLookupTable({0.01, 0.02}, {1, 5000}, {1, 1}, "t"), InputError);
  EXPECT_THROW(IrLookupTable({0.01, 0.02}, {1, 2}, {1}, "t"), InputError);
}

TEST(IrSweep, FitsTheFaceOnTableFromTheRecordedSweep) {
  const auto sweep = read_sweep(sample_sweep());
  ASSERT_EQ(sweep.size(), 57600u);  // 8 sensors x 40 distances x 9 angles x 2 surfaces x 10
  const IrLookupModel m = fit_lookup_model(sweep, "arena_wall", false, sample_sweep());
  // Independently: sensor 6 at 14 mm face-on on the white wall.
  double sum = 0, sum_sq = 0;
  int n = 0;
  for (const auto& r : sweep)
    if (r.sensor == 6 && std::lround(r.distance_m * 1e3) == 14 && r.angle_rad == 0 &&
        r.surface == "arena_wall") {
      sum += r.reading, sum_sq += double(r.reading) * r.reading, ++n;
    }
  ASSERT_EQ(n, 10);
  const double mean = sum / n, sd = std::sqrt((sum_sq - sum * sum / n) / (n - 1));
  EXPECT_NEAR(m.sensors[6].reading_at(0.014), mean, 1e-9);
  EXPECT_NEAR(m.sensors[6].noise_at(0.014), std::sqrt(3.0) * sd, 1e-9);
  EXPECT_EQ(m.sensors[6].distance_m().size(), 40u);
  // The response falls with distance and the sensors differ from each other.
  for (int i = 0; i < kIrSensorCount; ++i)
    EXPECT_GT(m.sensors[i].reading_at(0.01), 3 * m.sensors[i].reading_at(0.04));
  EXPECT_GT(std::abs(m.sensors[6].reading_at(0.02) - m.sensors[5].reading_at(0.02)), 100);
  // The grey panel reflects less than the white wall.
  const IrLookupModel grey = fit_lookup_model(sweep, "grey_panel", false, sample_sweep());
  EXPECT_LT(grey.sensors[0].reading_at(0.02), 0.8 * m.sensors[0].reading_at(0.02));
  // Pooled: one table for all.
  const IrLookupModel pooled = fit_lookup_model(sweep, "arena_wall", true, sample_sweep());
  EXPECT_EQ(pooled.sensors[0].reading(), pooled.sensors[7].reading());
}

void expect_bad_sweep(const std::string& body, const std::string& fragment) {
  test::ScratchDir dir;
  const std::string path =
      dir.write("s.csv", "sensor,distance_mm,angle_deg,surface,reading\n" + body);
  try {
    read_sweep(path);
    FAIL() << "accepted: " << body;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(IrSweep, RefusesBadRows) {
  expect_bad_sweep("0,10,0,arena_wall,500\n0,-4,0,arena_wall,500\n",
                   "s.csv:3: distance_mm is negative");
  expect_bad_sweep("0,ten,0,arena_wall,500\n", "s.csv:2: distance_mm is not a finite number");
  expect_bad_sweep("0,nan,0,arena_wall,500\n", "s.csv:2: distance_mm is not a finite number");
  expect_bad_sweep("8,10,0,arena_wall,500\n", "s.csv:2: sensor index 8 is outside 0..7");
  expect_bad_sweep("0,10,0,arena_wall\n", "s.csv:2: expected 5 fields");
  expect_bad_sweep("0,10,0,arena_wall,5000\n", "s.csv:2: reading 5000 is outside");
  expect_bad_sweep("", "s.csv: sweep holds no readings");
}

TEST(IrSweep, RefusesTooFewPointsToFit) {
  test::ScratchDir dir;
  std::string body = "sensor,distance_mm,angle_deg,surface,reading\n";
  for (int s = 0; s < 8; ++s) body += std::to_string(s) + ",10,0,arena_wall,500\n";
  const std::string path = dir.write("s.csv", body);
  EXPECT_THROW(fit_lookup_model(read_sweep(path), "arena_wall", false, path), InputError);
  EXPECT_THROW(fit_lookup_model(read_sweep(sample_sweep()), "chalkboard", false, path), InputError);
}

}  // namespace
}  // namespace foresight
