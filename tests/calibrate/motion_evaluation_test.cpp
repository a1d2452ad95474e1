// Evaluating the motion model on tracked runs: from each run's own start, through the tracked
// pivot, per horizon.
#include "calibrate/motion_evaluation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "foresight/core/error.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

/// What a tracking system following `pivot` would have recorded of `centre`.
RobotTrack as_tracked(RobotTrack centre, const TrackingCalibration& pivot) {
  for (Pose2& p : centre.pose) p = pivot_pose_from_robot(p, pivot);
  return centre;
}

TEST(MotionEvaluation, ExplainsRunsOfTheModelItselfThroughTheirPivot) {
  const Scene scene = load_scene(SceneFiles{});
  const auto sim = make_simulator(scene);
  const TrackingCalibration pivot{0.01, -0.004};
  const std::vector<RobotTrack> centres = {test::simulated_track(scene, 12.0, 0.0, 40),
                                           test::simulated_track(scene, 12.0, 0.0, 42)};
  const std::vector<RobotTrack> runs = {as_tracked(centres[0], pivot),
                                        as_tracked(centres[1], pivot)};
  MotionEvaluationSettings s;
  s.horizons_s = {5.0, 10.0};
  s.samples = 40;
  const MotionEvaluation ev = evaluate_motion(*sim, runs, pivot, s);
  ASSERT_EQ(ev.runs.size(), 2u);
  ASSERT_EQ(ev.horizons.size(), 2u);
  for (const MotionRunEvaluation& r : ev.runs) {
    // The start is the centre, not the tracked point.
    EXPECT_NEAR(r.start.x_m, 0.0, 1e-12);
    EXPECT_NEAR(r.start.y_m, 0.0, 1e-12);
    ASSERT_EQ(r.horizons.size(), 2u);
    for (const MotionEndpoint& e : r.horizons) {
      EXPECT_LT(e.error_m, 0.01) << r.tracking << " at " << e.horizon_s;
      EXPECT_DOUBLE_EQ(e.error_m, std::hypot(e.predicted_mean_m[0] - e.observed_m[0],
                                             e.predicted_mean_m[1] - e.observed_m[1]));
    }
  }
  for (std::size_t h = 0; h < 2; ++h) {
    const double a = ev.runs[0].horizons[h].error_m, b = ev.runs[1].horizons[h].error_m;
    EXPECT_DOUBLE_EQ(ev.horizons[h].endpoint_error_m, (a + b) / 2.0);
    EXPECT_DOUBLE_EQ(ev.horizons[h].endpoint_error_rms_m, std::sqrt((a * a + b * b) / 2.0));
  }
  // The same runs tracked at the centre: the same starts, and predictions that differ by the
  // pivot's offset (1.08 cm), turned with the robot.
  const MotionEvaluation at_centre = evaluate_motion(*sim, centres, TrackingCalibration{}, s);
  for (std::size_t r = 0; r < 2; ++r) {
    EXPECT_NEAR(at_centre.runs[r].start.theta_rad, ev.runs[r].start.theta_rad, 1e-12);
    for (std::size_t h = 0; h < 2; ++h) {
      const auto& a = at_centre.runs[r].horizons[h].predicted_mean_m;
      const auto& b = ev.runs[r].horizons[h].predicted_mean_m;
      EXPECT_NEAR(std::hypot(a[0] - b[0], a[1] - b[1]), std::hypot(0.01, 0.004), 2e-4);
    }
  }
}

TEST(MotionEvaluation, RefusesARunNotTrackedAtAHorizon) {
  const Scene scene = load_scene(SceneFiles{});
  const auto sim = make_simulator(scene);
  MotionEvaluationSettings s;
  s.horizons_s = {20.0};
  s.samples = 2;
  const std::vector<RobotTrack> runs = {test::simulated_track(scene, 10.0, 0.0, 40)};
  EXPECT_THROW(evaluate_motion(*sim, runs, TrackingCalibration{}, s), InputError);
  s.horizons_s.clear();
  try {
    evaluate_motion(*sim, runs, TrackingCalibration{}, s);
    ADD_FAILURE() << "no horizons accepted";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "horizons_s");
  }
}

}  // namespace
}  // namespace foresight
