// Running sweep jobs (foresight/study/sweep_run.hpp) and the `sweep` verb's contract.
#include "foresight/study/sweep_run.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "foresight/core/error.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {
using test::ScratchDir;

/// A spec of `seeds` seeds over the sample's faulty long run, 5 rollouts a window.
std::string small_spec(const ScratchDir& dir, const std::string& seeds = "[1, 2]") {
  return dir.write("spec.yaml",
                   "sweep: small\naxes:\n  samples: [5]\n  seed: " + seeds +
                       "\n  run:\n    - {file: " +
                       test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv") +
                       ", fault_onset_s: 60, fault: left=0.85}\n");
}

TEST(SweepRun, AJobWritesItsResultOnceAndAFinishedJobIsNotRunAgain) {
  const ScratchDir dir;
  const SweepPlan plan = plan_sweep(small_spec(dir));
  SweepRunner runner(1);
  const std::string results = dir.file("results");
  EXPECT_EQ(runner.run_into(plan.jobs[1], plan.jobs.size(), results), JobOutcome::ran);
  const std::string path = job_result_path(results, plan.jobs[1]);
  const std::string first = test::read_file(path);
  ASSERT_FALSE(first.empty());
  EXPECT_NE(first.find("\"fault\":\"left=0.85\""), std::string::npos);
  EXPECT_EQ(runner.run_into(plan.jobs[1], plan.jobs.size(), results), JobOutcome::already_done);
  EXPECT_EQ(test::read_file(path), first);
  EXPECT_TRUE(std::filesystem::exists(results + "/sweep.json"));
  // The other seed: another result.
  EXPECT_EQ(runner.run_into(plan.jobs[0], plan.jobs.size(), results), JobOutcome::ran);
  EXPECT_NE(test::read_file(job_result_path(results, plan.jobs[0])), first);
}

TEST(SweepRun, AJobsBytesDoNotDependOnThreadsOrOnTheRunner) {
  const ScratchDir dir;
  const SweepPlan plan = plan_sweep(small_spec(dir, "[3]"));
  SweepRunner one(1), two(2);
  const std::string a = one.run(plan.jobs[0]);
  EXPECT_EQ(a, two.run(plan.jobs[0]));
  EXPECT_EQ(a, SweepRunner(1).run(plan.jobs[0]));
  // Every window of the 120 s run at 10 s, the ones after the onset flagged or not as detect says.
  EXPECT_NE(a.find("\"t1_s\":120.0"), std::string::npos) << a.substr(0, 400);
}

TEST(SweepRun, AResultsFolderOfAnotherSpecIsRefused) {
  const ScratchDir dir;
  const SweepPlan a = plan_sweep(small_spec(dir, "[1]"));
  const SweepPlan b = plan_sweep(small_spec(dir, "[1, 2, 3]"));
  SweepRunner runner(1);
  const std::string results = dir.file("results");
  runner.run_into(a.jobs[0], a.jobs.size(), results);
  const std::string message =
      test::error_of([&] { runner.run_into(b.jobs[0], b.jobs.size(), results); });
  EXPECT_NE(message.find("holds the results of another sweep"), std::string::npos) << message;
}

TEST(SweepRun, ASyntheticJobMakesItsRunAndGivesTheSameBytesAgain) {
  const ScratchDir dir;
  const std::string spec = dir.write(
      "syn.yaml",
      "axes:\n  samples: [30]\n  period_s: [10]\n  run:\n"
      "    - synthetic: {fault: left=0.5@30, duration_s: 60, count: 1, dropout_rate: 0.01}\n");
  const SweepPlan plan = plan_sweep(spec);
  ASSERT_EQ(plan.jobs.size(), 1u);
  SweepRunner runner(1);
  const std::string r = runner.run(plan.jobs[0]);
  EXPECT_EQ(r, SweepRunner(2).run(plan.jobs[0]));
  EXPECT_NE(r.find("\"onset_s\":30.0"), std::string::npos) << r.substr(0, 300);
  EXPECT_NE(r.find("synthetic raycast left=0.5@30 run 1"), std::string::npos) << r.substr(0, 300);
  // Six 10 s windows over the 60 s run; a wheel at half speed from 30 s is far off the healthy
  // prediction: the first window flagged is the one that starts at the onset. (30 rollouts: the
  // covariance of 5 Student-t rollouts is too unsure to score a healthy window by.)
  const nlohmann::json j = nlohmann::json::parse(r);
  ASSERT_EQ(j.at("windows").size(), 6u);
  double first_flagged_t0_s = -1.0;
  for (const nlohmann::json& w : j.at("windows"))
    if (first_flagged_t0_s < 0 && w.value("flag", false)) first_flagged_t0_s = w.at("t0_s");
  EXPECT_EQ(first_flagged_t0_s, 30.0) << r;
}

TEST(SweepRun, AJobThatFailsLeavesNoResultsFolder) {
  const ScratchDir dir;
  // A run that was sound when the sweep was planned (a bad one is refused then), spoilt since.
  const std::string bad_run =
      dir.write("bad.tracking.csv",
                test::read_file(test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv")));
  const std::string spec =
      dir.write("spec.yaml", "axes:\n  samples: [5]\n  run:\n    - " + bad_run + "\n");
  const SweepPlan plan = plan_sweep(spec);
  dir.write("bad.tracking.csv", "not,a,tracking,export\n1,2,3,4\n");
  SweepRunner runner(1);
  const std::string results = dir.file("results");
  const std::string message =
      test::error_of([&] { runner.run_into(plan.jobs[0], plan.jobs.size(), results); });
  EXPECT_EQ(message.rfind("job 0: " + bad_run, 0), 0u) << message;
  EXPECT_FALSE(std::filesystem::exists(results));
}

TEST(SweepRun, JobIndicesTakeRangesAndListsAndRefuseTheRest) {
  EXPECT_EQ(parse_job_indices("3", 5), std::vector<int>{3});
  EXPECT_EQ(parse_job_indices("0-2,4", 5), (std::vector<int>{0, 1, 2, 4}));
  // Strictly decimal, as the integer flags: no spaces on either side, sign or other base.
  for (const char* bad : {"5", "-1", "2-1", "x", "", "1,,2", "3-9", "1.5", " 3", "3 ", "+3", "0x3",
                          "1- 2", "99999999999999999999"}) {
    const std::string m = test::error_of([&] { parse_job_indices(bad, 5); });
    EXPECT_NE(m.find("job"), std::string::npos) << bad << " -> " << m;
  }
}

TEST(SweepVerb, RunsTheJobOfTheSlurmArrayTaskAndRefusesAnIndexOutOfRange) {
  const ScratchDir dir;
  const std::string spec = small_spec(dir);
  const std::string jobs = dir.file("jobs.jsonl"), results = dir.file("results");
  ASSERT_EQ(test::run_foresight("sweep plan " + test::quoted(spec) + " --out " + test::quoted(jobs))
                .exit_code,
            0);
  ::setenv("SLURM_ARRAY_TASK_ID", "1", 1);
  const test::CommandResult r = test::run_foresight(
      "sweep run " + test::quoted(jobs) + " --results " + test::quoted(results) + " --json");
  ::setenv("SLURM_ARRAY_TASK_ID", "2", 1);
  const test::CommandResult out_of_range = test::run_foresight(
      "sweep run " + test::quoted(jobs) + " --results " + test::quoted(results));
  ::unsetenv("SLURM_ARRAY_TASK_ID");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).at("ran"), nlohmann::json::array({1})) << r.out;
  test::expect_refused(out_of_range, "SLURM_ARRAY_TASK_ID");
  EXPECT_NE(out_of_range.err.find("out of range"), std::string::npos) << out_of_range.err;
  test::expect_refused(test::run_foresight("sweep run " + test::quoted(jobs) + " --results " +
                                           test::quoted(results)),
                       "--job");
  test::expect_refused(test::run_foresight("sweep run " + test::quoted(jobs) + " --results " +
                                           test::quoted(results) + " --job 7"),
                       "out of range");
  // Merging before every job ran: refused, and nothing written.
  const test::CommandResult merge = test::run_foresight("sweep merge " + test::quoted(results) +
                                                        " --out " + test::quoted(dir.file("t")));
  test::expect_refused(merge, "1 of 2 jobs have no result (the first: job 0)");
  EXPECT_FALSE(std::filesystem::exists(dir.file("t/sweep.csv")));
  // The tables never go into a results folder (their sweep.json would replace its marker).
  const std::string marker = test::read_file(results + "/sweep.json");
  test::expect_refused(test::run_foresight("sweep merge " + test::quoted(results) + " --out " +
                                           test::quoted(results)),
                       "is a sweep's results folder");
  EXPECT_EQ(test::read_file(results + "/sweep.json"), marker);
}

TEST(SweepVerb, ABadSpecLeavesNoJobsFile) {
  const ScratchDir dir;
  const std::string spec = dir.write("bad.yaml", "axes:\n  seed: []\n");
  const test::CommandResult r = test::run_foresight("sweep plan " + test::quoted(spec) + " --out " +
                                                    test::quoted(dir.file("j")));
  test::expect_refused(r, spec + ":2:");
  EXPECT_FALSE(std::filesystem::exists(dir.file("j")));
}

}  // namespace
}  // namespace foresight
