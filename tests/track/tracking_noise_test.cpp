// The tracking-noise estimator (tracking_noise.hpp) recovers the jitter put on a run the model
// makes, ignores the robot's own motion, and skips triples with a dropped frame.
#include "foresight/track/tracking_noise.hpp"

#include <gtest/gtest.h>

#include "foresight/model/scene.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

TEST(TrackingNoise, RecoversTheJitterOfAModelRun) {
  const Scene scene = load_scene(SceneFiles{});
  const RobotTrack track = test::model_run(scene, {0.0, 0.0, 0.5}, 60.0, 1, 0.3e-3, 4e-3);
  const TrackingNoise n = estimate_tracking_noise(track);
  EXPECT_EQ(n.second_differences, long(track.size()) - 2);
  EXPECT_NEAR(n.position_sd_m, 0.3e-3, 0.015e-3);
  EXPECT_NEAR(n.heading_sd_rad, 4e-3, 0.2e-3);
}

TEST(TrackingNoise, TheRobotsOwnMotionAddsAlmostNothing) {
  const Scene scene = load_scene(SceneFiles{});
  const TrackingNoise n =
      estimate_tracking_noise(test::model_run(scene, {0.0, 0.0, 0.5}, 60.0, 2, 0.0, 0.0));
  EXPECT_LT(n.position_sd_m, 0.02e-3);
  EXPECT_LT(n.heading_sd_rad, 0.3e-3);
}

TEST(TrackingNoise, LeavesOutTriplesAcrossADroppedFrame) {
  const Scene scene = load_scene(SceneFiles{});
  const RobotTrack full = test::model_run(scene, {0.1, 0.0, 2.0}, 30.0, 3, 0.3e-3, 4e-3);
  RobotTrack dropped;
  for (std::size_t i = 0; i < full.size(); ++i)
    if (i % 7 != 3) dropped.t_s.push_back(full.t_s[i]), dropped.pose.push_back(full.pose[i]);
  const TrackingNoise n = estimate_tracking_noise(dropped);
  // Of each 6 frames kept in a row, 4 triples are equally spaced.
  EXPECT_LT(n.second_differences, long(dropped.size()) * 5 / 6);
  EXPECT_NEAR(n.position_sd_m, 0.3e-3, 0.02e-3);
  EXPECT_NEAR(n.heading_sd_rad, 4e-3, 0.3e-3);
  // Frame by frame, as a stream, the same.
  TrackingNoiseEstimator e;
  for (std::size_t i = 0; i < dropped.size(); ++i) e.add(dropped.t_s[i], dropped.pose[i]);
  EXPECT_EQ(e.estimate().position_sd_m, n.position_sd_m);
}

}  // namespace
}  // namespace foresight
