// ROC analysis: curves as scikit-learn computes them, window labels, the run manifest, and
// alarms: latency and false alarms per hour.
#include "foresight/detect/roc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "foresight/core/error.hpp"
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

TEST(Roc, LabelsWindowsAroundTheOnset) {
  EXPECT_EQ(label_window(50, 60, 60.0), WindowLabel::healthy);
  EXPECT_EQ(label_window(60, 70, 60.0), WindowLabel::faulty);
  EXPECT_EQ(label_window(55, 65, 60.0), WindowLabel::excluded);
  EXPECT_EQ(label_window(100, 110, std::nullopt), WindowLabel::healthy);
}

TEST(Roc, SuggestsThresholdsByTheDocumentedRule) {
  EXPECT_NEAR(suggested_threshold(0.0340, true), 0.045, 1e-12);  // 40.8 mm -> 45 mm
  EXPECT_NEAR(suggested_threshold(0.0636, true), 0.080, 1e-12);  // 76.3 mm -> 80 mm
  EXPECT_NEAR(suggested_threshold(0.025, true), 0.030, 1e-12);   // exactly 30 mm stays
  EXPECT_NEAR(suggested_threshold(50.7, false), 65.0, 1e-12);
}

DetectionWindow window(double t0, double t1, double d) {
  DetectionWindow w;
  w.t0_s = t0;
  w.t1_s = t1;
  w.distance_m = d;
  w.mahalanobis = d * 1000.0;
  return w;
}

TEST(Roc, CountsLatencyAndFalseAlarms) {
  std::vector<LabelledRun> runs(2);
  // A run with a fault at 25 s: one false alarm at 10-20 s, the straddling 20-30 s window
  // alarms (latency 5 s), and so does 30-40 s.
  runs[0].onset_s = 25.0;
  runs[0].run.windows = {window(0, 10, 0.01), window(10, 20, 0.05), window(20, 30, 0.06),
                         window(30, 40, 0.07)};
  // A healthy run of 3 windows without alarm.
  runs[1].run.windows = {window(0, 10, 0.01), window(10, 20, 0.02), window(20, 30, 0.01)};
  const AlarmSummary a = summarise_alarms(runs, 1, DetectionScore::distance, 0.04);
  EXPECT_EQ(a.negatives, 5);  // 2 healthy windows of the faulty run, 3 of the healthy one
  EXPECT_EQ(a.false_positives, 1);
  EXPECT_EQ(a.positives, 1);  // 30-40 s; 20-30 s straddles the onset
  EXPECT_EQ(a.true_positives, 1);
  EXPECT_NEAR(a.healthy_hours, 50.0 / 3600.0, 1e-15);
  EXPECT_NEAR(a.false_alarms_per_hour, 72.0, 1e-9);
  ASSERT_EQ(a.latency_s.size(), 1u);
  ASSERT_TRUE(a.latency_s[0].has_value());
  EXPECT_DOUBLE_EQ(*a.latency_s[0], 5.0);
  EXPECT_EQ(a.detected_runs, 1);
  EXPECT_DOUBLE_EQ(*a.mean_latency_s, 5.0);

  const AlarmSummary high = summarise_alarms(runs, 1, DetectionScore::distance, 0.1);
  EXPECT_EQ(high.detected_runs, 0);
  EXPECT_FALSE(high.latency_s[0].has_value());
  EXPECT_FALSE(high.mean_latency_s.has_value());

  std::vector<double> scores;
  std::vector<bool> faulty;
  labelled_scores(runs, DetectionScore::distance, scores, faulty);
  EXPECT_EQ(scores.size(), 6u);
  EXPECT_EQ(std::count(faulty.begin(), faulty.end(), true), 1);
}

TEST(Roc, ReadsAManifest) {
  test::ScratchDir dir;
  const std::string m = dir.write("runs.csv", "file,fault_onset_s\nlong/a.csv,60\n\n/abs/b.csv,\n");
  const std::vector<ManifestRun> runs = read_run_manifest(m);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].file, dir.path() + "/long/a.csv");
  ASSERT_TRUE(runs[0].onset_s.has_value());
  EXPECT_DOUBLE_EQ(*runs[0].onset_s, 60.0);
  EXPECT_EQ(runs[1].file, "/abs/b.csv");
  EXPECT_FALSE(runs[1].onset_s.has_value());
  EXPECT_EQ(runs[1].line, 4);
}

TEST(Roc, RefusesBadManifests) {
  test::ScratchDir dir;
  const auto refused = [&](const std::string& name, const std::string& text,
                           const std::string& where) {
    const std::string path = dir.write(name, text);
    try {
      read_run_manifest(path);
      ADD_FAILURE() << name << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path + where), std::string::npos) << e.what();
    }
  };
  refused("empty.csv", "", ": ");
  refused("header.csv", "path,onset\na.csv,1\n", ":1:");
  refused("short.csv", "file,fault_onset_s\na.csv\n", ":2:");
  refused("nan.csv", "file,fault_onset_s\na.csv,nan\n", ":2:");
  refused("negative.csv", "file,fault_onset_s\na.csv,-1\n", ":2:");
  refused("none.csv", "file,fault_onset_s\n", ": ");
  refused("cut.csv", "file,fault_onset_s\na.csv,6", ":2:");
  refused("binary.csv", std::string("file,fault_onset_s\n\0\1\2,3\n", 25), ":2:");
}

}  // namespace
}  // namespace foresight
