// Merging sweep results (study/sweep_merge.hpp): the statistics on hand-made results
// whose answers are known, the intervals, and the refusals.
#include "study/sweep_merge.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "detect/roc.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {
using test::ScratchDir;

struct Window {
  double t0, t1, score, p;
  bool flag;
};

/// Writes the result of job `index` (fault label `fault`, onset `onset` or < 0 for none) with
/// `windows` into `dir`, as sweep run writes one.
void write_result(const ScratchDir& dir, int index, const std::string& period,
                  const std::string& fault, double onset, const std::vector<Window>& windows,
                  const std::string& hash = "00000000000000aa") {
  std::ostringstream s;
  s << "{\"id\":\"job" << index << "\",\"index\":" << index << ",\"spec_hash\":\"" << hash
    << "\",\"group\":[[\"period_s\",\"" << period << "\"]],\"run\":{\"source\":\"r\",\"fault\":\""
    << fault << "\",\"onset_s\":";
  if (onset < 0)
    s << "null";
  else
    s << onset;
  s << "},\"score_name\":\"surprise\",\"threshold\":2.0,\"windows\":[";
  for (std::size_t k = 0; k < windows.size(); ++k) {
    const Window& w = windows[k];
    s << (k ? "," : "") << "{\"t0_s\":" << w.t0 << ",\"t1_s\":" << w.t1
      << ",\"skipped\":false,\"score\":" << w.score << ",\"p_value\":" << w.p
      << ",\"distance_m\":0.01,\"mahalanobis\":1.0,\"flag\":" << (w.flag ? "true" : "false") << "}";
  }
  s << "],\"first_alarm_s\":null}\n";
  dir.write("job" + std::to_string(index) + ".json", s.str());
}

void write_marker(const ScratchDir& dir, int jobs, const std::string& hash = "00000000000000aa") {
  dir.write("sweep.json",
            "{\"spec_hash\":\"" + hash + "\",\"jobs\":" + std::to_string(jobs) + "}\n");
}

TEST(SweepMerge, StatisticsAreThoseOfThePooledWindows) {
  const ScratchDir dir;
  write_marker(dir, 3);
  // Healthy: four windows, one flagged (one episode), p-values 0.05, 0.3, 0.6, 0.9.
  write_result(dir, 0, "10", "none", -1,
               {{0, 10, 0.5, 0.3, false},
                {10, 20, 2.5, 0.05, true},
                {20, 30, 0.2, 0.6, false},
                {30, 40, 0.1, 0.9, false}});
  // Faulty from 20 s: one healthy window before (p 0.7), one straddling (left out), two faulty.
  write_result(dir, 1, "10", "left=0.85", 15,
               {{0, 10, 0.3, 0.7, false},
                {10, 20, 1.0, 0.2, false},
                {20, 30, 3.0, 0.001, true},
                {30, 40, 0.05, 0.95, false}});
  write_result(dir, 2, "10", "left=0.85", 15,
               {{0, 10, 0.4, 0.5, false}, {20, 30, 0.8, 0.3, false}});
  const SweepTables t = merge_sweep(dir.path(), 500);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.axes, std::vector<std::string>{"period_s"});
  const SweepRow& h = t.rows[0];
  EXPECT_EQ(h.fault, "none");
  EXPECT_EQ(h.jobs, 3);
  EXPECT_EQ(h.windows, 6);  // 4 + 1 + 1
  EXPECT_DOUBLE_EQ(h.false_alarms_per_h.estimate, 1.0 / (60.0 / 3600.0));
  EXPECT_DOUBLE_EQ(h.share_p_ge_0_1.estimate, 5.0 / 6.0);
  EXPECT_DOUBLE_EQ(h.share_p_ge_0_5.estimate, 4.0 / 6.0);  // 0.6, 0.9, 0.7, 0.5
  const SweepRow& f = t.rows[1];
  EXPECT_EQ(f.fault, "left=0.85");
  EXPECT_EQ(f.jobs, 2);
  EXPECT_EQ(f.windows, 3);
  const RocCurve roc = roc_curve({3.0, 0.05, 0.8, 0.5, 2.5, 0.2, 0.1, 0.3, 0.4},
                                 {true, true, true, false, false, false, false, false, false});
  EXPECT_DOUBLE_EQ(f.auc.estimate, roc.auc);
  EXPECT_DOUBLE_EQ(f.detected_share.estimate, 0.5);
  EXPECT_DOUBLE_EQ(f.latency_s.estimate, 15.0);  // t1 30 - onset 15
  for (const Interval* i : {&f.detected_share, &f.auc}) {
    EXPECT_LE(i->low, i->estimate);
    EXPECT_GE(i->high, i->estimate);
    EXPECT_LT(i->low, i->high);  // the jobs disagree: the interval has width
  }
  // The same results, the same tables, bit for bit.
  EXPECT_EQ(sweep_json(t), sweep_json(merge_sweep(dir.path(), 500)));
  EXPECT_NE(sweep_csv(t).find("period_s,fault,jobs,windows,false_alarms_per_h,"),
            std::string::npos);
}

TEST(SweepMerge, JobsThatAgreeGiveAnIntervalOfNoWidth) {
  const ScratchDir dir;
  write_marker(dir, 4);
  for (int k = 0; k < 4; ++k)
    write_result(dir, k, "5", "none", -1, {{0, 5, 0.1, 0.4, false}, {5, 10, 0.2, 0.7, false}});
  const SweepTables t = merge_sweep(dir.path(), 200);
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0].share_p_ge_0_5.low, 0.5);
  EXPECT_EQ(t.rows[0].share_p_ge_0_5.high, 0.5);
  EXPECT_TRUE(std::isnan(t.rows[0].auc.estimate));  // no fault: no AUC
}

TEST(SweepMerge, GroupsAreKeptApartInTheOrderOfTheirFirstJob) {
  const ScratchDir dir;
  write_marker(dir, 2);
  write_result(dir, 0, "10", "none", -1, {{0, 10, 0.1, 0.2, false}});
  write_result(dir, 1, "5", "none", -1, {{0, 5, 0.1, 0.8, false}});
  const SweepTables t = merge_sweep(dir.path(), 100);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].group[0].second, "10");
  EXPECT_EQ(t.rows[0].share_p_ge_0_5.estimate, 0.0);
  EXPECT_EQ(t.rows[1].share_p_ge_0_5.estimate, 1.0);
}

TEST(SweepMerge, MissingForeignAndBrokenResultsAreRefused) {
  {
    const ScratchDir dir;
    write_marker(dir, 5);
    write_result(dir, 0, "10", "none", -1, {{0, 10, 0.1, 0.2, false}});
    write_result(dir, 2, "10", "none", -1, {{0, 10, 0.1, 0.2, false}});
    test::expect_input_error_message(
        [&] { merge_sweep(dir.path()); },
        dir.path() + ": 3 of 5 jobs have no result (the first: job 1)");
  }
  {
    const ScratchDir dir;
    write_marker(dir, 1);
    write_result(dir, 0, "10", "none", -1, {{0, 10, 0.1, 0.2, false}}, "00000000000000bb");
    EXPECT_NE(test::error_of([&] { merge_sweep(dir.path()); }).find("a result of another sweep"),
              std::string::npos);
  }
  {
    const ScratchDir dir;
    write_marker(dir, 1);
    dir.write("job0.json", "{\"id\": \"x\"");
    EXPECT_NE(test::error_of([&] { merge_sweep(dir.path()); }).find("not a sweep result"),
              std::string::npos);
  }
  {
    const ScratchDir dir;
    EXPECT_NE(test::error_of([&] { merge_sweep(dir.path()); }).find("no sweep.json"),
              std::string::npos);
  }
  {
    const ScratchDir dir;  // an edited marker must not make the merge allocate without bound
    write_marker(dir, 2000000000);
    EXPECT_NE(test::error_of([&] { merge_sweep(dir.path()); }).find("a sweep of 2000000000 jobs"),
              std::string::npos);
  }
}

TEST(SweepMerge, PercentileIntervalInterpolatesBetweenOrderStatistics) {
  std::vector<double> v;
  for (int k = 100; k >= 0; --k) v.push_back(k);  // 0..100, unsorted
  const auto [lo, hi] = percentile_interval(v);
  EXPECT_DOUBLE_EQ(lo, 2.5);
  EXPECT_DOUBLE_EQ(hi, 97.5);
  std::vector<double> none;
  EXPECT_TRUE(std::isnan(percentile_interval(none).first));
}

}  // namespace
}  // namespace foresight
