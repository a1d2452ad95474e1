// The minimal model against the recorded robot: the shipped sample of healthy repeats.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "foresight/predictor.hpp"
#include "foresight/tracking.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

/// Mean tracked floor position of the e-puck at time `t_s` over the sample's healthy repeats.
std::array<double, 2> mean_tracked_position(double t_s, int& runs) {
  std::array<double, 2> sum{0.0, 0.0};
  runs = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(test::repo_path("data/sample/repeats"))) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("healthy_", 0) != 0 || name.find(".tracking.csv") == std::string::npos) continue;
    const MotiveTake take = read_motive_csv(entry.path().string());
    const FloorTrack track = to_floor_track(find_body(take, "epuck"), UpAxis::Y);
    std::size_t best = track.size();
    for (std::size_t i = 0; i < track.size(); ++i)
      if (track.valid[i] &&
          (best == track.size() || std::abs(track.t_s[i] - t_s) < std::abs(track.t_s[best] - t_s)))
        best = i;
    EXPECT_LT(std::abs(track.t_s[best] - t_s), 0.05) << name;
    sum[0] += track.pose[best].x_m;
    sum[1] += track.pose[best].y_m;
    ++runs;
  }
  if (runs > 0) sum = {sum[0] / runs, sum[1] / runs};
  return sum;
}

TEST(MinimalAccuracy, FiveSecondPredictionMatchesTheRecordedHealthyRepeats) {
  int runs = 0;
  const std::array<double, 2> observed = mean_tracked_position(5.0, runs);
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
