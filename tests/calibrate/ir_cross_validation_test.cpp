// Cross-validation of the ray IR model on the recorded sweep.
#include "calibrate/ir_cross_validation.hpp"

#include <gtest/gtest.h>

#include "foresight/calibrate/ir_evaluation.hpp"
#include "foresight/model/fidelity.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

TEST(IrCrossValidation, ScoresEachHalfOnTheOtherNearItsNoiseFloor) {
  FORESIGHT_STATISTICAL_TEST();
  const auto sweep = read_sweep(test::repo_path("data/sample/ir_sweep.csv"));
  IrRayFitOptions o;
  o.rays_per_sensor = fidelity_preset("raycast").rays_per_sensor;
  const std::vector<IrFold> folds = cross_validate_ray_model(sweep, o, "sweep");
  ASSERT_EQ(folds.size(), 4u);
  for (std::size_t k = 0; k < folds.size(); ++k) {
    const IrFold& f = folds[k];
    EXPECT_EQ(f.split, k < 2 ? SweepSplit::repeats : SweepSplit::cells);
    EXPECT_EQ(f.fit_half, int(k % 2));
    // The bar: within 1.25 times the RMS spread of repeated readings.
    EXPECT_LE(f.rms_counts, 1.25 * f.noise_floor_counts)
        << to_string(f.split) << " " << f.fit_half << ": " << f.rms_counts << " vs floor "
        << f.noise_floor_counts;
    for (int i = 0; i < kIrSensorCount; ++i)
      EXPECT_LE(f.per_sensor_rms_counts[i], 1.35 * f.per_sensor_noise_floor_counts[i]) << i;
    // The grey panel reflects less than the white wall.
    EXPECT_GT(f.model.reflectance.at("grey_panel"), 0.2);
    EXPECT_LT(f.model.reflectance.at("grey_panel"), 0.8);
    // The face-on lookup tables cannot follow the angle: the ray model is far better.
    const IrEvaluation lookup = evaluate_lookup_model(
        fit_lookup_model(split_sweep(sweep, f.split, f.fit_half), "arena_wall", false, "train"),
        split_sweep(sweep, f.split, 1 - f.fit_half));
    EXPECT_GT(lookup.rms_counts, 3.0 * f.rms_counts);
  }
}

// Cheap enough for the sanitizer build: each fold's model is the fit of exactly its half, scored
// on the other half only (a fold that saw the whole sweep would score the readings it fitted).
TEST(IrCrossValidation, EachFoldIsTheFitOfItsHalfScoredOnTheOther) {
  const auto sweep = read_sweep(test::repo_path("data/sample/ir_sweep.csv"));
  IrRayFitOptions o;
  o.rays_per_sensor = 1;
  o.passes = 1;
  o.max_iterations = 2;
  const std::vector<IrFold> folds = cross_validate_ray_model(sweep, o, "sweep");
  ASSERT_EQ(folds.size(), 4u);
  for (const std::size_t k : {std::size_t(1), std::size_t(2)}) {  // one fold of each split
    const IrFold& f = folds[k];
    EXPECT_EQ(f.split, k < 2 ? SweepSplit::repeats : SweepSplit::cells);
    const std::vector<SweepReading> fit_half = split_sweep(sweep, f.split, f.fit_half);
    const std::vector<SweepReading> other = split_sweep(sweep, f.split, 1 - f.fit_half);
    ASSERT_FALSE(fit_half.empty());
    ASSERT_FALSE(other.empty());
    EXPECT_LT(fit_half.size(), sweep.size());
    const IrRayFit own = fit_ray_model(fit_half, o, "half");
    for (int i = 0; i < kIrSensorCount; ++i)
      EXPECT_EQ(test::double_bits(f.model.sensors[i].gain_counts),
                test::double_bits(own.model.sensors[i].gain_counts))
          << to_string(f.split) << " " << f.fit_half << " sensor " << i;
    EXPECT_EQ(f.rms_counts,
              evaluate_ray_model(own.model, o.rays_per_sensor, other, "other").rms_counts);
  }
}

}  // namespace
}  // namespace foresight
