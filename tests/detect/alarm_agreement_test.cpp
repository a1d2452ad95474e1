// Batch detection, live detection (detect --follow) and a sweep's merge decide a run's first
// alarm and latency by one rule (foresight/detect/alarms.hpp AlarmTally): on a run flagged
// before its onset (a false alarm) the three agree.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "detect/window_fields.hpp"
#include "foresight/detect/alarms.hpp"
#include "study/sweep_merge.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

using nlohmann::json;
using test::quoted;

const std::string kAgreementRun = "data/sample/long/fault_at_60s_a.tracking.csv";
// Every window whose prediction misses by a millimetre is flagged: alarms from the start.
const std::string kAgreementFlags =
    " --samples 20 --onset 60 --score distance --threshold 0.001 --smooth 1 --json";

/// A sweep's results folder holding one job: the batch run's windows as sweep run writes them.
void write_results(const test::ScratchDir& dir, const json& batch) {
  dir.write("sweep.json", R"({"spec_hash":"00000000000000aa","jobs":1})"
                          "\n");
  json windows = json::array();
  for (const json& w : batch.at("windows")) {
    json r = json::object();
    for (const SweepWindowField& f : sweep_window_fields()) {
      const WindowField& field = window_field(f.window);
      if (w.at("skipped").get<bool>() && field.defined == WindowFieldDefined::scored) continue;
      r[f.key] = w.at(field.json_key);
    }
    windows.push_back(r);
  }
  const json result = {{"id", "job0"},
                       {"index", 0},
                       {"spec_hash", "00000000000000aa"},
                       {"run", {{"source", kAgreementRun}, {"fault", "left"}, {"onset_s", 60.0}}},
                       {"group", json::array({json::array({"score", "distance"})})},
                       {"score_name", "distance"},
                       {"threshold", 0.001},
                       {"windows", windows},
                       {"first_alarm_s", batch.at("first_alarm_s")}};
  dir.write("job0.json", result.dump() + "\n");
}

TEST(AlarmAgreement, BatchFollowAndMergeGiveOneFirstAlarmAndLatencyAfterAFalseAlarm) {
  const std::string run = test::repo_path(kAgreementRun);
  const test::CommandResult b =
      test::run_foresight("detect --tracking " + quoted(run) + kAgreementFlags);
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const json batch = json::parse(b.out);
  // The run is flagged before its onset: a false alarm, then the fault.
  ASSERT_TRUE(batch.at("first_alarm_s").is_number());
  const double first_alarm_s = batch.at("first_alarm_s").get<double>();
  ASSERT_LT(first_alarm_s, 60.0);
  ASSERT_GT(batch.at("false_alarms_before_onset").get<int>(), 0);
  ASSERT_TRUE(batch.at("latency_s").is_number());
  const double latency_s = batch.at("latency_s").get<double>();
  EXPECT_GT(latency_s, 0.0);  // the first flagged window ending after the onset

  const test::CommandResult f = test::run_foresight_fed(
      "cat " + quoted(run), "detect --follow --tracking -" + kAgreementFlags);
  ASSERT_EQ(f.exit_code, 0) << f.err;
  std::istringstream lines(f.out);
  json summary;
  for (std::string l; std::getline(lines, l);) {
    const json r = json::parse(l);
    if (r.at("event") == "summary") summary = r;
  }
  ASSERT_EQ(summary.at("bodies").size(), 1u) << f.out;
  const json& body = summary.at("bodies")[0];
  EXPECT_EQ(body.at("first_alarm_s").get<double>(), first_alarm_s);
  ASSERT_TRUE(body.at("latency_s").is_number()) << body;
  EXPECT_EQ(body.at("latency_s").get<double>(), latency_s);

  const test::ScratchDir dir;
  write_results(dir, batch);
  const SweepTables t = merge_sweep(dir.path(), 20);
  ASSERT_EQ(t.rows.size(), 2u);  // the healthy row, then the fault's
  EXPECT_EQ(t.rows[1].fault, "left");
  EXPECT_EQ(t.rows[1].latency_s.estimate, latency_s);
  EXPECT_EQ(t.rows[1].detected_share.estimate, 1.0);
}

TEST(AlarmAgreement, TheTallyIsRunAlarmsWindowByWindow) {
  // Flagged before the onset at 25 s (10-20 s), not in the straddling window, then at 30-40 s.
  DetectionRun run;
  const bool flags[] = {false, true, false, true};
  for (int i = 0; i < 4; ++i) {
    DetectionWindow w;
    w.t0_s = 10.0 * i;
    w.t1_s = w.t0_s + 10.0;
    w.fault = flags[i];
    run.windows.push_back(w);
  }
  AlarmTally tally(25.0);
  for (const DetectionWindow& w : run.windows) tally.add(w.t0_s, w.t1_s, w.skipped, w.fault);
  const RunAlarms a = run_alarms(run, 25.0);
  ASSERT_TRUE(a.latency_s.has_value());
  EXPECT_EQ(*a.latency_s, 15.0);  // 40 s, the end of the first flagged window after 25 s
  EXPECT_EQ(tally.alarms().latency_s, a.latency_s);
  EXPECT_EQ(tally.alarms().false_alarm_windows, 1);
  EXPECT_EQ(a.false_alarm_windows, 1);
  EXPECT_EQ(tally.alarms().healthy_windows, a.healthy_windows);
}

}  // namespace
}  // namespace foresight
