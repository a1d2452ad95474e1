// Alarms over labelled runs: window labels, latency, false alarms per hour and false-alarm
// episodes.
#include "foresight/detect/alarms.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "detect/roc.hpp"

namespace foresight {
namespace {

TEST(Alarms, LabelsWindowsAroundTheOnset) {
  EXPECT_EQ(label_window(50, 60, 60.0), WindowLabel::healthy);
  EXPECT_EQ(label_window(60, 70, 60.0), WindowLabel::faulty);
  EXPECT_EQ(label_window(55, 65, 60.0), WindowLabel::excluded);
  EXPECT_EQ(label_window(100, 110, std::nullopt), WindowLabel::healthy);
}

DetectionWindow window(double t0, double t1, double d) {
  DetectionWindow w;
  w.t0_s = t0;
  w.t1_s = t1;
  w.distance_m = d;
  w.mahalanobis = d * 1000.0;
  return w;
}

TEST(Alarms, CountsLatencyAndFalseAlarms) {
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

TEST(Alarms, ConsecutiveFlaggedHealthyWindowsAreOneEpisode) {
  DetectionRun run;
  // Flagged windows 10-20, 20-30 and (past the skipped 30-40 s) 40-50 s: one episode of false
  // alarms before the onset at 60 s; the alarm of 60-70 s, raised at its end, comes 10 s after.
  const bool flags[] = {false, true, true, false, true, false, true};
  for (int i = 0; i < 7; ++i) {
    DetectionWindow w = window(10.0 * i, 10.0 * (i + 1), 0.0);
    w.fault = flags[i];
    run.windows.push_back(w);
  }
  run.windows[3].skipped = true;  // a skipped window neither flags nor ends an episode
  const RunAlarms a = run_alarms(run, 60.0);
  EXPECT_EQ(a.healthy_windows, 5);
  EXPECT_EQ(a.false_alarm_windows, 3);
  EXPECT_EQ(a.false_alarm_episodes, 1);
  ASSERT_TRUE(a.latency_s.has_value());
  EXPECT_DOUBLE_EQ(*a.latency_s, 10.0);
  EXPECT_DOUBLE_EQ(a.healthy_s, 50.0);
  const RunAlarms healthy = run_alarms(run, std::nullopt);
  EXPECT_FALSE(healthy.latency_s.has_value());
  EXPECT_EQ(healthy.false_alarm_windows, 4);
  EXPECT_EQ(healthy.false_alarm_episodes, 2);
}

}  // namespace
}  // namespace foresight
