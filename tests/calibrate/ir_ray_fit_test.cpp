#include "foresight/calibrate/ir_ray_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "calibrate/sweep_geometry.hpp"
#include "core/rng.hpp"
#include "foresight/calibrate/ir_evaluation.hpp"
#include "foresight/core/error.hpp"
#include "foresight/model/fidelity.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

constexpr double kDeg = M_PI / 180.0;

int preset_rays() { return fidelity_preset("raycast").rays_per_sensor; }

// Where a ray from the origin at angle theta meets the line through (d, 0) with normal angle a,
// by solving the 2x2 system origin + t u = (d, 0) + s v, v the sheet's direction.
double ray_line_distance(double theta, double d, double a) {
  const double ux = std::cos(theta), uy = std::sin(theta);
  const double vx = -std::sin(a), vy = std::cos(a);
  const double det = ux * (-vy) - uy * (-vx);
  return (d * (-vy) - 0.0 * (-vx)) / det;
}

TEST(SweepGeometry, FlatSheetHitsAgreeWithALineIntersection) {
  IrRayParameters p;
  p.beam_sd_rad = 0.2;
  p.mounting_error_rad = 0.05;
  const RayFan fan = make_ray_fan(p, 7);
  for (double a_deg : {-60.0, -15.0, 0.0, 30.0, 60.0}) {
    const double a = a_deg * kDeg;
    const std::vector<RayHit> hits = flat_sheet_hits(p, fan, 0.02, a, 0.4, 0.12);
    ASSERT_EQ(hits.size(), fan.angle_rad.size());
    for (std::size_t j = 0; j < hits.size(); ++j) {
      const double t = ray_line_distance(fan.angle_rad[j], 0.02, a);
      const bool expect_hit = std::cos(fan.angle_rad[j] - a) > 0.0 && t <= 0.12;
      ASSERT_EQ(hits[j].hit, expect_hit) << a_deg << " " << j;
      if (!expect_hit) continue;
      EXPECT_NEAR(hits[j].distance_m, t, 1e-12);
      EXPECT_NEAR(hits[j].cos_incidence, std::cos(fan.angle_rad[j] - a), 1e-12);
      EXPECT_EQ(hits[j].reflectance, 0.4);
    }
  }
  // A ray along the sheet's normal meets it at the perpendicular distance, face-on.
  RayFan one{{30 * kDeg}, {1.0}};
  auto h = flat_sheet_hits(one, 0.02, 30 * kDeg, 1.0, 0.12);
  EXPECT_NEAR(h[0].distance_m, 0.02 * std::cos(30 * kDeg), 1e-12);
  EXPECT_NEAR(h[0].cos_incidence, 1.0, 1e-12);
  // Parallel to the sheet or pointing away: no hit; beyond the range: no hit.
  one.angle_rad = {-60 * kDeg};
  EXPECT_FALSE(flat_sheet_hits(one, 0.02, 30 * kDeg, 1.0, 0.12)[0].hit);
  one.angle_rad = {0.0};
  EXPECT_FALSE(flat_sheet_hits(one, 0.2, 0.0, 1.0, 0.12)[0].hit);
  EXPECT_TRUE(flat_sheet_hits(one, 0.11, 0.0, 1.0, 0.12)[0].hit);
}

TEST(SweepGeometry, TheShellStandsInTheMirroredSheetsPlaceTouchingItsPlane) {
  const double d = 0.02, r = kEpuckShellRadiusM;
  for (double b_deg : {-60.0, -30.0, 0.0, 15.0, 45.0, 60.0}) {
    const double b = b_deg * kDeg;
    // The ray towards the shell's centre, at -b, meets it face-on at its nearest point, the
    // foot of the perpendicular from the sensor onto the sheet at (d, -b)'s plane.
    RayFan one{{-b}, {1.0}};
    const RayHit h = shell_hits(one, d, b, r, 0.6, 0.12)[0];
    ASSERT_TRUE(h.hit) << b_deg;
    EXPECT_NEAR(h.distance_m, flat_sheet_hits(one, d, -b, 1.0, 0.12)[0].distance_m, 1e-12);
    EXPECT_NEAR(h.distance_m, d * std::cos(b), 1e-12);
    EXPECT_NEAR(h.cos_incidence, 1.0, 1e-12);
    EXPECT_EQ(h.reflectance, 0.6);
    // Every other ray meets it no nearer, and hits it where the sheet's plane is not crossed.
    IrRayParameters p;
    p.beam_sd_rad = 0.3;
    p.mounting_error_rad = 0.04;
    const RayFan fan = make_ray_fan(p, 9);
    const std::vector<RayHit> hits = shell_hits(fan, d, b, r, 1.0, 0.12);
    const std::vector<RayHit> sheet = flat_sheet_hits(fan, d, -b, 1.0, 0.12);
    for (std::size_t j = 0; j < hits.size(); ++j) {
      if (!hits[j].hit) continue;
      EXPECT_GE(hits[j].distance_m, d * std::cos(b) - 1e-12);
      ASSERT_TRUE(sheet[j].hit);
      EXPECT_GE(hits[j].distance_m, sheet[j].distance_m - 1e-12);
    }
  }
  // The placement is mirrored in the bearing: a fan mirrored with it sees the same.
  IrRayParameters p;
  p.beam_sd_rad = 0.15;
  p.mounting_error_rad = 0.05;
  IrRayParameters q = p;
  q.mounting_error_rad = -0.05;
  const double at = shell_mean_reading(p, make_ray_fan(p, 7), 0.01, 30 * kDeg, r, 1.0, 0.12);
  EXPECT_NEAR(at, shell_mean_reading(q, make_ray_fan(q, 7), 0.01, -30 * kDeg, r, 1.0, 0.12),
              1e-12 * at);
  // A fan turned clockwise sees a shell at a positive bearing more than one turned
  // counter-clockwise does.
  EXPECT_GT(shell_mean_reading(q, make_ray_fan(q, 7), 0.01, 30 * kDeg, r, 1.0, 0.12), at);
}

TEST(IrRayModel, ExpectedReadingIsTheMeanOfTheClampedNoisyReading) {
  IrRayParameters p;
  p.noise_floor_counts = 6.0;
  p.noise_fraction = 0.03;
  for (double mean : {60.0, 1500.0, 3950.0, 4095.0, 4300.0}) {
    Rng rng(7, std::uint64_t(mean));
    double sum = 0.0;
    const int n = 40000;
    for (int i = 0; i < n; ++i) sum += noisy_ray_reading(p, mean, true, rng);
    const double se = ray_reading_sd(p, mean) / std::sqrt(double(n));
    EXPECT_NEAR(sum / n, expected_ray_reading(p, mean), 4.0 * se + 0.05) << mean;
  }
  EXPECT_LT(expected_ray_reading(p, 4095.0), 4095.0 - 20.0);  // half the readings saturate
  p.noise_floor_counts = p.noise_fraction = 0.0;
  EXPECT_EQ(expected_ray_reading(p, 5000.0), 4095.0);
}

// A sweep of the recorded layout (40 distances, 9 angles, 2 surfaces, 10 readings) drawn from
// the model itself with known parameters.
std::vector<SweepReading> synthetic_sweep(const IrRayModel& truth, int rays, std::uint64_t seed) {
  std::vector<SweepReading> sweep;
  for (int i = 0; i < kIrSensorCount; ++i) {
    const IrRayParameters& p = truth.sensors[i];
    const RayFan fan = make_ray_fan(p, rays);
    Rng rng(seed, std::uint64_t(i));
    for (const auto& [surface, rho] : truth.reflectance)
      for (int d_mm = 2; d_mm <= 80; d_mm += 2)
        for (int a_deg = -60; a_deg <= 60; a_deg += 15) {
          const double mean =
              flat_sheet_mean_reading(p, fan, d_mm * 1e-3, a_deg * kDeg, rho, truth.max_range_m);
          for (int k = 0; k < 10; ++k)
            sweep.push_back(
                {i, d_mm * 1e-3, a_deg * kDeg, surface, noisy_ray_reading(p, mean, true, rng)});
        }
  }
  return sweep;
}

// Eight sensors like the recorded ones, and two sheets.
IrRayModel typical_truth() {
  IrRayModel truth;
  truth.reflectance = {{"arena_wall", 1.0}, {"grey_panel", 0.45}};
  for (int i = 0; i < kIrSensorCount; ++i) {
    IrRayParameters& p = truth.sensors[i];
    p.gain_counts = 60000.0 + 8000.0 * i;
    p.offset_counts = 50.0 + 2.0 * i;
    p.falloff_distance_m = 0.012 + 0.0005 * i;
    p.falloff_exponent = 3.6 + 0.05 * i;
    p.falloff_shape = 0.5;
    p.angle_exponent = 1.1;
    p.angle_knee_exponent = 1.0 + 0.02 * i;
    p.beam_sd_rad = 0.14;
    p.mounting_error_rad = (i - 3.5) * 0.012;
    p.noise_floor_counts = 6.0;
    p.noise_fraction = 0.031;
  }
  return truth;
}

// What the fits of synthetic sweeps share: the typical truth, the raycast preset's rays, and the
// sheets' sweep drawn from them (seed 11).
class SyntheticSweepFit : public ::testing::Test {
 protected:
  static IrRayFitOptions preset_options() {
    IrRayFitOptions o;
    o.rays_per_sensor = preset_rays();
    return o;
  }
  const IrRayModel truth = typical_truth();
  const IrRayFitOptions o = preset_options();
  const std::vector<SweepReading> sheets = synthetic_sweep(truth, o.rays_per_sensor, 11);
};

TEST_F(SyntheticSweepFit, RecoversTheParametersOfDataFromTheModelWithinTheirUncertainty) {
  FORESIGHT_STATISTICAL_TEST();
  const IrRayFit f = fit_ray_model(sheets, o, "synthetic");
  EXPECT_TRUE(f.converged);
  EXPECT_NEAR(f.reduced_chi2, 1.0, 0.15);
  int within_2se = 0, total = 0;
  const auto check = [&](double fitted, double true_value, double se, const std::string& what) {
    EXPECT_GT(se, 0.0) << what;
    EXPECT_LE(std::abs(fitted - true_value), 4.0 * se)
        << what << ": " << fitted << " vs " << true_value << " +- " << se;
    within_2se += std::abs(fitted - true_value) <= 2.0 * se;
    ++total;
  };
  for (int i = 0; i < kIrSensorCount; ++i) {
    const IrRayParameters& p = f.model.sensors[i];
    const IrRayParameters& t = truth.sensors[i];
    const IrRayParameters& s = f.standard_error[i];
    const std::string n = "sensor " + std::to_string(i) + " ";
    check(p.gain_counts, t.gain_counts, s.gain_counts, n + "gain");
    check(p.offset_counts, t.offset_counts, s.offset_counts, n + "offset");
    check(p.falloff_distance_m, t.falloff_distance_m, s.falloff_distance_m, n + "knee");
    check(p.falloff_exponent, t.falloff_exponent, s.falloff_exponent, n + "exponent");
    check(p.falloff_shape, t.falloff_shape, s.falloff_shape, n + "shape");
    check(p.angle_exponent, t.angle_exponent, s.angle_exponent, n + "angle exponent");
    check(p.angle_knee_exponent, t.angle_knee_exponent, s.angle_knee_exponent,
          n + "knee angle exponent");
    check(p.beam_sd_rad, t.beam_sd_rad, s.beam_sd_rad, n + "beam");
    check(p.mounting_error_rad, t.mounting_error_rad, s.mounting_error_rad, n + "mounting");
    check(p.noise_floor_counts, t.noise_floor_counts, s.noise_floor_counts, n + "noise floor");
    check(p.noise_fraction, t.noise_fraction, s.noise_fraction, n + "noise fraction");
  }
  check(f.model.reflectance.at("grey_panel"), 0.45, f.reflectance_standard_error.at("grey_panel"),
        "grey");
  // Errors that are honest are not inflated either: most parameters lie within two of them.
  EXPECT_GE(within_2se, int(0.85 * total)) << within_2se << " of " << total;
}

// The shell sweep's layout (40 distances, 9 bearings, 10 readings) drawn from `truth`'s sensors
// cast against the cylinder, with a shell of reflectance `rho`.
std::vector<SweepReading> synthetic_shell_sweep(const IrRayModel& truth, int rays, double rho,
                                                std::uint64_t seed) {
  std::vector<SweepReading> sweep;
  for (int i = 0; i < kIrSensorCount; ++i) {
    const IrRayParameters& p = truth.sensors[i];
    const RayFan fan = make_ray_fan(p, rays);
    Rng rng(seed, std::uint64_t(100 + i));
    for (int d_mm = 2; d_mm <= 80; d_mm += 2)
      for (int a_deg = -60; a_deg <= 60; a_deg += 15) {
        const double mean = shell_mean_reading(p, fan, d_mm * 1e-3, a_deg * kDeg,
                                               kEpuckShellRadiusM, rho, truth.max_range_m);
        for (int k = 0; k < 10; ++k)
          sweep.push_back({i, d_mm * 1e-3, a_deg * kDeg, kEpuckShellSurface,
                           noisy_ray_reading(p, mean, true, rng)});
      }
  }
  return sweep;
}

TEST_F(SyntheticSweepFit, RecoversASyntheticShellReflectanceAndKeepsTheSheetsFit) {
  FORESIGHT_STATISTICAL_TEST();
  std::vector<SweepReading> both = sheets;
  const std::vector<SweepReading> shell = synthetic_shell_sweep(truth, o.rays_per_sensor, 0.62, 12);
  both.insert(both.end(), shell.begin(), shell.end());
  const IrRayFit alone = fit_ray_model(sheets, o, "sheets");
  const IrRayFit f = fit_ray_model(both, o, "both");
  EXPECT_TRUE(f.converged);
  const double rho = f.model.reflectance.at(kEpuckShellSurface);
  const double se = f.reflectance_standard_error.at(kEpuckShellSurface);
  EXPECT_GT(se, 0.0);
  EXPECT_LT(se, 0.02);
  EXPECT_LE(std::abs(rho - 0.62), 4.0 * se) << rho << " +- " << se;
  EXPECT_NEAR(f.shell_reduced_chi2, 1.0, 0.25);
  const IrSurfaceResiduals& r = f.per_surface.at(kEpuckShellSurface);
  EXPECT_LT(r.rms_counts, 1.1 * r.noise_floor_counts);
  EXPECT_EQ(r.readings, long(shell.size()));
  // The sheets' parameters are the same bytes with or without the shell's cells.
  for (int i = 0; i < kIrSensorCount; ++i)
    for (const IrRayField& k : kIrRayFields)
      EXPECT_EQ(f.model.sensors[i].*k.member, alone.model.sensors[i].*k.member) << i << k.key;
  EXPECT_EQ(f.model.reflectance.at("grey_panel"), alone.model.reflectance.at("grey_panel"));
  // And a shell of another reflectance is told apart.
  std::vector<SweepReading> darker = sheets;
  const auto dark = synthetic_shell_sweep(truth, o.rays_per_sensor, 0.3, 13);
  darker.insert(darker.end(), dark.begin(), dark.end());
  EXPECT_NEAR(fit_ray_model(darker, o, "darker").model.reflectance.at(kEpuckShellSurface), 0.3,
              0.02);
}

TEST(IrRayFit, RefusesTooFewPoints) {
  const auto sweep = read_sweep(test::repo_path("data/sample/ir_sweep.csv"));
  std::vector<SweepReading> few;
  for (const SweepReading& r : sweep)
    if (r.sensor != 3 || (r.distance_m < 0.0065 && r.angle_rad == 0.0)) few.push_back(r);
  try {
    fit_ray_model(few, IrRayFitOptions{}, "few.csv");
    FAIL() << "fitted sensor 3 from 3 cells";
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("few.csv: too few points to fit the ray model of sensor 3"),
        std::string::npos)
        << e.what();
  }
}

TEST(SweepSplit, HalvesArePartitions) {
  const auto sweep = read_sweep(test::repo_path("data/sample/ir_sweep.csv"));
  const auto cells = sweep_cells(sweep);
  EXPECT_EQ(cells.size(), 5760u);
  const auto half = sweep_cells(split_sweep(sweep, SweepSplit::repeats, 1));
  EXPECT_EQ(half.size(), 5760u);
  for (const auto& c : half) EXPECT_EQ(c.readings.size(), 5u);
  const auto a = sweep_cells(split_sweep(sweep, SweepSplit::cells, 0));
  const auto b = sweep_cells(split_sweep(sweep, SweepSplit::cells, 1));
  EXPECT_EQ(a.size() + b.size(), 5760u);
  EXPECT_EQ(a.size(), b.size());
  EXPECT_NEAR(sweep_noise_floor(cells), 18.65, 0.5);
}

}  // namespace
}  // namespace foresight
