// ROC analysis: curves as scikit-learn computes them, and the detector's ROC at one period.
#include "detect/roc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "foresight/core/error.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

TEST(Roc, MatchesScikitLearnOnItsDocumentationExample) {
  // sklearn.metrics.roc_curve([0, 0, 1, 1], [0.1, 0.4, 0.35, 0.8], drop_intermediate=False):
  // thresholds [inf, 0.8, 0.4, 0.35, 0.1], fpr [0, 0, 0.5, 0.5, 1], tpr [0, 0.5, 0.5, 1, 1].
  const RocCurve c = roc_curve({0.1, 0.4, 0.35, 0.8}, {false, false, true, true});
  ASSERT_EQ(c.points.size(), 5u);
  const double thresholds[] = {INFINITY, 0.8, 0.4, 0.35, 0.1};
  const double fpr[] = {0, 0, 0.5, 0.5, 1}, tpr[] = {0, 0.5, 0.5, 1, 1};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(c.points[i].threshold, thresholds[i]);
    EXPECT_DOUBLE_EQ(c.points[i].fpr, fpr[i]);
    EXPECT_DOUBLE_EQ(c.points[i].tpr, tpr[i]);
  }
  EXPECT_DOUBLE_EQ(c.auc, 0.75);  // sklearn.metrics.roc_auc_score gives 0.75
  EXPECT_DOUBLE_EQ(c.tpr_at_zero_fpr, 0.5);
  EXPECT_DOUBLE_EQ(c.zero_fpr_threshold, 0.8);
  EXPECT_DOUBLE_EQ(c.healthy_max, 0.4);
  EXPECT_EQ(c.positives, 2);
  EXPECT_EQ(c.negatives, 2);
}

TEST(Roc, TiedScoresAreOneThreshold) {
  const RocCurve c = roc_curve({0.5, 0.5, 0.5, 0.2}, {false, true, true, false});
  ASSERT_EQ(c.points.size(), 3u);
  EXPECT_DOUBLE_EQ(c.points[1].threshold, 0.5);
  EXPECT_DOUBLE_EQ(c.points[1].tpr, 1.0);
  EXPECT_DOUBLE_EQ(c.points[1].fpr, 0.5);
  EXPECT_DOUBLE_EQ(c.auc, 0.75);
  EXPECT_DOUBLE_EQ(c.tpr_at_zero_fpr, 0.0);
}

TEST(Roc, PerfectAndInvertedScores) {
  EXPECT_DOUBLE_EQ(roc_curve({1, 2, 3, 4}, {false, false, true, true}).auc, 1.0);
  EXPECT_DOUBLE_EQ(roc_curve({1, 2, 3, 4}, {false, false, true, true}).tpr_at_zero_fpr, 1.0);
  EXPECT_DOUBLE_EQ(roc_curve({4, 3, 2, 1}, {false, false, true, true}).auc, 0.0);
  EXPECT_THROW(roc_curve({1, 2}, {false, false}), InputError);
}

TEST(Roc, SuggestsThresholdsByTheDocumentedRule) {
  EXPECT_NEAR(suggested_threshold(0.0340, true), 0.045, 1e-12);  // 40.8 mm -> 45 mm
  EXPECT_NEAR(suggested_threshold(0.0636, true), 0.080, 1e-12);  // 76.3 mm -> 80 mm
  EXPECT_NEAR(suggested_threshold(0.025, true), 0.030, 1e-12);   // exactly 30 mm stays
  EXPECT_NEAR(suggested_threshold(50.7, false), 65.0, 1e-12);
}

TEST(Roc, ForOnePeriodSeparatesAFaultTheModelItselfMade) {
  // Without the calibration's process noise (see detector_test's FindsAFault...).
  Scene scene = load_scene(SceneFiles{});
  scene.calibration.spread.process.clear();
  const auto sim = make_simulator(scene);
  std::vector<LabelledTrack> tracks;
  tracks.push_back({test::simulated_track(scene, 40.0, 40.0, 700), 40.0});
  tracks.push_back({test::simulated_track(scene, 60.0, 0.0, 800), std::nullopt});
  DetectorSettings s;
  s.samples = 8;
  s.seed = 5;
  s.score = DetectionScore::distance;
  s.threshold = 0.02;
  const PeriodRoc r = roc_for_period(*sim, tracks, s, 10.0);
  ASSERT_TRUE(r.available) << r.reason;
  EXPECT_EQ(r.period_s, 10.0);
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_EQ(r.runs[0].run.windows.size(), 8u);
  EXPECT_EQ(r.runs[0].run.settings.period_s, 10.0);
  const RocCurve& d = r.curves[static_cast<int>(DetectionScore::distance)];
  EXPECT_EQ(d.positives, 4);  // 40-50 ... 70-80 s of the faulty run
  EXPECT_EQ(d.negatives, 4 + 6);
  EXPECT_GT(d.auc, 0.9);
  // The operating point is the settings' score and threshold, and it finds the fault.
  EXPECT_EQ(r.operating.threshold, 0.02);
  EXPECT_EQ(r.operating.faulty_runs, 1);
  // Without a faulty window there is no curve, and the reason says so.
  const PeriodRoc healthy = roc_for_period(*sim, {tracks[1]}, s, 10.0);
  EXPECT_FALSE(healthy.available);
  EXPECT_NE(healthy.reason.find("no faulty window"), std::string::npos) << healthy.reason;
}

}  // namespace
}  // namespace foresight
