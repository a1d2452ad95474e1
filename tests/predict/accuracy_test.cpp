// The minimal model against the recorded robot: the shipped sample of healthy repeats.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "foresight/predict/predictor.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "foresight/track/motive_csv.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

TEST(MinimalAccuracy, FiveSecondPredictionMatchesTheRecordedHealthyRepeats) {
  int runs = 0;
  const std::array<double, 2> observed = test::healthy_repeats_mean_at(5.0, runs);
  ASSERT_GE(runs, 3);
  const Scene scene = load_scene(SceneFiles{});
  const auto sim = make_simulator(scene);
  PredictionRequest request;
  request.start = {0.2, -0.2, 45.0 * M_PI / 180.0};
  request.horizon_s = 5.0;
  request.samples = 200;
  const Prediction p = predict(*sim, request);
  const double error_m = std::hypot(p.mean_m[0] - observed[0], p.mean_m[1] - observed[1]);
  RecordProperty("endpoint_error_m", std::to_string(error_m));
  EXPECT_LT(error_m, 0.010) << "predicted (" << p.mean_m[0] << ", " << p.mean_m[1]
                            << "), observed (" << observed[0] << ", " << observed[1] << ") over "
                            << runs << " runs";
  // It moved: the robot covers about 13 cm in 5 s, so a stuck model would be far off.
  EXPECT_GT(std::hypot(p.mean_m[0] - 0.2, p.mean_m[1] + 0.2), 0.1);
}

}  // namespace
}  // namespace foresight
