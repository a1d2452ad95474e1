// Cross-validation of the ray IR model on the recorded sweep.
#include "foresight/calibrate/ir_cross_validation.hpp"

#include <gtest/gtest.h>

#include "foresight/calibrate/ir_evaluation.hpp"
#include "foresight/model/fidelity.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

TEST(IrCrossValidation, ScoresEachHalfOnTheOtherNearItsNoiseFloor) {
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

}  // namespace
}  // namespace foresight
