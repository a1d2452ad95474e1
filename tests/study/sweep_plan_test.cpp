// The sweep spec and the jobs file (foresight/study/sweep_plan.hpp, docs/sweep.md).
#include "foresight/study/sweep_plan.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "support/test_support.hpp"

namespace foresight {
namespace {
using test::ScratchDir;

const std::string kRun =
    "  run:\n    - file: RUN\n      fault_onset_s: 60\n      fault: left=0.85\n";

/// A spec in `dir` whose axes are `axes` (YAML lines), with RUN replaced by the sample's run.
std::string spec_file(const ScratchDir& dir, const std::string& axes,
                      const std::string& name = "spec.yaml") {
  std::string text = "sweep: t\naxes:\n" + axes;
  const std::string run = test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv");
  for (std::size_t at; (at = text.find("RUN")) != std::string::npos;) text.replace(at, 3, run);
  return dir.write(name, text);
}

TEST(SweepPlan, TheSmokeSpecIsSixteenJobsWithStableIdsAndGroupsWithoutReplicates) {
  const SweepPlan plan = plan_sweep(test::repo_path("examples/sweep/smoke.yaml"));
  ASSERT_EQ(plan.jobs.size(), 16u);
  EXPECT_EQ(plan.name, "smoke");
  std::set<std::string> ids;
  for (const SweepJob& j : plan.jobs) {
    ids.insert(j.id);
    EXPECT_EQ(j.spec_hash, plan.spec_hash);
    ASSERT_EQ(j.group.size(), 3u);  // fidelity, samples, period_s: not seed, not run
    EXPECT_EQ(j.group[0].first, "fidelity");
    EXPECT_EQ(j.group[2].first, "period_s");
    EXPECT_EQ(j.samples, 20);
    if (!j.run.synthetic) EXPECT_EQ(j.run.file.front(), '/');  // absolute: a job stands alone
  }
  EXPECT_EQ(ids.size(), 16u);
  // The last axis (run) turns fastest: 4 runs, then the next seed.
  EXPECT_EQ(plan.jobs[0].seed, 1u);
  EXPECT_EQ(plan.jobs[4].seed, 2u);
  EXPECT_FALSE(plan.jobs[0].run.synthetic.has_value());
  ASSERT_TRUE(plan.jobs[1].run.synthetic.has_value());
  EXPECT_EQ(plan.jobs[1].run.synthetic->run_seed, 1u);
  EXPECT_EQ(plan.jobs[2].run.synthetic->run_seed, 2u);
  EXPECT_EQ(plan.jobs[1].run.onset_s, 60.0);
  EXPECT_EQ(plan.jobs[3].run.fault, "none");
  EXPECT_FALSE(plan.jobs[3].run.onset_s.has_value());
  EXPECT_EQ(plan.jobs[0].period_s, 5.0);
  EXPECT_EQ(plan.jobs[8].period_s, 10.0);
  // Planned again: the same bytes.
  EXPECT_EQ(jobs_jsonl(plan), jobs_jsonl(plan_sweep(test::repo_path("examples/sweep/smoke.yaml"))));
}

TEST(SweepPlan, TheJobsFileReadsBackToTheSameJobs) {
  const ScratchDir dir;
  const SweepPlan plan = plan_sweep(test::repo_path("examples/sweep/smoke.yaml"));
  const std::string file = dir.write("jobs.jsonl", jobs_jsonl(plan));
  const std::vector<SweepJob> jobs = read_jobs(file);
  ASSERT_EQ(jobs.size(), plan.jobs.size());
  SweepPlan again{plan.name, plan.spec_hash, jobs};
  EXPECT_EQ(jobs_jsonl(again), jobs_jsonl(plan));
  // CRLF line ends (a jobs file edited on Windows) read the same.
  std::string crlf;
  for (const char c : jobs_jsonl(plan)) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_EQ(read_jobs(dir.write("crlf.jsonl", crlf)).size(), plan.jobs.size());
}

TEST(SweepPlan, AChangedAxisChangesTheSpecHashButNotTheIdsOfUnchangedJobs) {
  const ScratchDir dir;
  const SweepPlan a = plan_sweep(spec_file(dir, "  seed: [1, 2]\n" + kRun, "a.yaml"));
  const SweepPlan b = plan_sweep(spec_file(dir, "  seed: [1, 2, 3]\n" + kRun, "a.yaml"));
  ASSERT_EQ(a.jobs.size(), 2u);
  ASSERT_EQ(b.jobs.size(), 3u);
  EXPECT_NE(a.spec_hash, b.spec_hash);
  EXPECT_EQ(a.jobs[0].id, b.jobs[0].id);
  EXPECT_EQ(a.jobs[1].id, b.jobs[1].id);
}

TEST(SweepPlan, BadSpecsAreRefusedNamingFileAndLine) {
  const ScratchDir dir;
  struct Case {
    std::string axes;
    long line;
    std::string what;
  };
  const std::vector<Case> cases = {
      {"  seeds: [1, 2]\n" + kRun, 3, "unknown axis 'seeds'"},
      {"  seed: []\n" + kRun, 3, "axis seed is empty"},
      {"  period_s: [10, 0.005]\n" + kRun, 0, "period"},
      {"  samples: [2]\n" + kRun, 3, "samples"},
      {"  score: [loudness]\n" + kRun, 3, "score"},
      {"  seed: [1, 1]\n" + kRun, 0, "two jobs are the same"},
      {"  fidelity: [superfast]\n" + kRun, 3, "fidelity"},
      {"  run:\n    - /no/such/run.csv\n", 4, "no such file"},
      {"  run:\n    - synthetic: {fault: left=banana@60}\n", 4, "fault"},
      {"  run:\n    - synthetic: {fault: left=0.9, colour: red}\n", 0, "unknown key 'colour'"},
      {"  run:\n    - {size: 3}\n", 4, "a run is a file"},
  };
  for (const Case& c : cases) {
    const std::string path = spec_file(dir, c.axes);
    const std::string message = test::error_of([&] { plan_sweep(path); });
    EXPECT_EQ(message.rfind(path + ":", 0), 0u) << c.axes << " -> " << message;
    if (c.line > 0)
      EXPECT_EQ(message.rfind(path + ":" + std::to_string(c.line) + ":", 0), 0u) << message;
    EXPECT_NE(message.find(c.what), std::string::npos) << c.axes << " -> " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  // An unknown top-level key, and no axes.
  EXPECT_NE(test::error_of([&] {
              plan_sweep(dir.write("k.yaml", "sweep: t\nseeds: 3\naxes:\n  seed: 1\n"));
            }).find("unknown key 'seeds'"),
            std::string::npos);
  EXPECT_NE(test::error_of([&] { plan_sweep(dir.write("n.yaml", "sweep: t\n")); }).find("axes"),
            std::string::npos);
  EXPECT_NE(test::error_of([&] {
              plan_sweep(dir.write("r.yaml", "axes:\n  seed: [1]\n"));
            }).find("no run axis"),
            std::string::npos);
}

TEST(SweepPlan, ValuesWrittenDifferentlyAreOneValueListedTwice) {
  const ScratchDir dir;
  const std::string run = test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv");
  std::filesystem::create_directory(dir.file("r"));
  const std::string copy = dir.write("r/run.csv", test::read_file(run));
  const std::vector<std::string> twice = {
      "  period_s: [5, 5.0]\n" + kRun,
      "  samples: [20, 2e1]\n" + kRun,
      "  seed: [7, 7.0]\n" + kRun,
      "  threshold: [0.5, 5e-1]\n" + kRun,
      "  run:\n    - " + copy + "\n    - r/./run.csv\n",
      "  fidelity: [minimal.yaml, ./minimal.yaml]\n" + kRun,
  };
  dir.write("minimal.yaml", "preset: minimal\n");
  for (const std::string& axes : twice) {
    const std::string m = test::error_of([&] { plan_sweep(spec_file(dir, axes)); });
    EXPECT_NE(m.find("two jobs are the same"), std::string::npos) << axes << " -> " << m;
  }
}

TEST(SweepPlan, ARecordedRunLabelledFaultyWithoutAnOnsetIsRefused) {
  const ScratchDir dir;
  const std::string path = spec_file(dir, "  run:\n    - {file: RUN, fault: left=0.85}\n");
  const std::string m = test::error_of([&] { plan_sweep(path); });
  EXPECT_EQ(m.rfind(path + ":4:", 0), 0u) << m;
  EXPECT_NE(m.find("a fault without an onset"), std::string::npos) << m;
}

TEST(SweepPlan, AControlCharacterInALabelOrValueIsRefused) {
  const ScratchDir dir;
  for (const std::string& axes : std::vector<std::string>{
           "  run:\n    - {file: RUN, fault_onset_s: 60, fault: \"left\\nright\"}\n",
           "  score: [\"surprise\\t\"]\n" + kRun,
           "  run:\n    - synthetic: {fault: \"left=0.9\\n@30\"}\n"}) {
    const std::string m = test::error_of([&] { plan_sweep(spec_file(dir, axes)); });
    EXPECT_NE(m.find("control character"), std::string::npos) << axes << " -> " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
  // In a manifest's label column too.
  const std::string manifest =
      dir.write("runs.csv", "file,fault_onset_s,fault\n" +
                                test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv") +
                                ",60,left\x1b[31m\n");
  const std::string m = test::error_of(
      [&] { plan_sweep(spec_file(dir, "  run:\n    - manifest: " + manifest + "\n")); });
  EXPECT_NE(m.find("control character"), std::string::npos) << m;
}

TEST(SweepPlan, WhatAJobWouldRefuseIsRefusedWhenPlanned) {
  const ScratchDir dir;
  const std::string not_a_run = dir.write("notes.csv", "a,b\n1,2\n");
  const std::string short_run =
      dir.write("short.csv",
                "t_s,x_m,y_m,theta_rad\n0,0.2,-0.2,0.78\n1,0.21,-0.2,0.78\n"
                "2,0.22,-0.2,0.78\n");
  struct Case {
    std::string axes, what;
  };
  const std::vector<Case> cases = {
      // A start outside the arena (a job's check_start), and a disc of starts that reach past it.
      {"  run:\n    - synthetic: {x_m: 50, fault: left=0.9@30}\n", "synthetic run"},
      {"  run:\n    - synthetic: {start_disc_radius_m: 5, count: 20}\n", "synthetic run"},
      // A fault the robot has no part for.
      {"  run:\n    - synthetic: {fault: ir9=dead@30}\n", "synthetic"},
      // A recorded run that is no tracking file, directly and in a manifest.
      {"  run:\n    - " + not_a_run + "\n", "notes.csv"},
      {"  run:\n    - {file: " + not_a_run + ", fault_onset_s: 3}\n", "notes.csv"},
      // Runs shorter than one period: no window to detect in.
      {"  period_s: [10]\n  run:\n    - synthetic: {duration_s: 5}\n", "shorter than one 10 s"},
      {"  period_s: [1, 10]\n  run:\n    - " + short_run + "\n",
       "lasts 2 s, shorter than one 10 s"},
  };
  for (const Case& c : cases) {
    const std::string path = spec_file(dir, c.axes);
    const std::string m = test::error_of([&] { plan_sweep(path); });
    EXPECT_EQ(m.rfind(path + ":", 0), 0u) << c.axes << " -> " << m;
    EXPECT_NE(m.find(c.what), std::string::npos) << c.axes << " -> " << m;
  }
  const std::string manifest = dir.write("runs.csv", "file,fault_onset_s\nnotes.csv,5\n");
  const std::string m = test::error_of(
      [&] { plan_sweep(spec_file(dir, "  run:\n    - manifest: " + manifest + "\n")); });
  EXPECT_NE(m.find(manifest + ":2: run: " + not_a_run), std::string::npos) << m;
}

TEST(SweepPlan, AProductBeyondTheMaximumIsRefusedBeforeExpanding) {
  const ScratchDir dir;
  std::string seeds = "  seed: [0", samples = "  samples: [3";
  for (int k = 1; k < 1000; ++k) seeds += ", " + std::to_string(k);
  for (int k = 4; k < 104; ++k) samples += ", " + std::to_string(k);
  const std::string path = spec_file(dir, seeds + "]\n" + samples + "]\n" + kRun);
  const std::string message = test::error_of([&] { plan_sweep(path); });
  EXPECT_NE(message.find("more than 100000 jobs"), std::string::npos) << message;
}

TEST(SweepPlan, EditedOrMixedJobsFilesAreRefused) {
  const ScratchDir dir;
  const SweepPlan a = plan_sweep(spec_file(dir, "  seed: [1, 2]\n" + kRun, "a.yaml"));
  const SweepPlan b = plan_sweep(spec_file(dir, "  seed: [1, 2, 3]\n" + kRun, "b.yaml"));
  std::string text = jobs_jsonl(a);
  const std::string edited =
      dir.write("edited.jsonl", text.replace(text.find("\"samples\":100"), 13, "\"samples\":101"));
  test::expect_input_error([&] { read_jobs(edited); }, edited, 1, "does not match");
  const std::string first_a = jobs_jsonl(a).substr(0, jobs_jsonl(a).find('\n') + 1);
  const std::string b_text = jobs_jsonl(b);
  const std::string second_b = b_text.substr(b_text.find('\n') + 1);
  const std::string mixed = dir.write("mixed.jsonl", first_a + second_b);
  test::expect_input_error([&] { read_jobs(mixed); }, mixed, 2, "another spec");
  const std::string junk = dir.write("junk.jsonl", "{\"index\": 0}\n");
  test::expect_input_error([&] { read_jobs(junk); }, junk, 1, "not a sweep job");
  const std::string empty = dir.write("empty.jsonl", "");
  EXPECT_NE(test::error_of([&] { read_jobs(empty); }).find("holds no jobs"), std::string::npos);
}

}  // namespace
}  // namespace foresight
