// An interrupted run leaves the directory exactly as it was: every writing verb is sent SIGINT,
// SIGTERM or SIGHUP at several points of its run; afterwards no temporary file or folder is
// left, no child process (the plotting script) is still running, and a re-run succeeds.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "support/test_support.hpp"

extern char** environ;

namespace foresight {
namespace {

namespace fs = std::filesystem;
using test::quoted;

/// Whether any process but this one has `fragment` in its command line.
bool process_running_with(const std::string& fragment) {
  for (const fs::directory_entry& e : fs::directory_iterator("/proc")) {
    const std::string pid = e.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    if (pid == std::to_string(::getpid())) continue;
    std::ifstream in(e.path() / "cmdline", std::ios::binary);
    std::string cmdline((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (cmdline.find(fragment) != std::string::npos) return true;
  }
  return false;
}

/// Starts the CLI with `args` (shell words), its output discarded; returns its pid.
pid_t start(const std::string& args) {
  const std::string command =
      "exec '" + std::string(FORESIGHT_CLI_PATH) + "' " + args + " >/dev/null 2>&1";
  const char* argv[] = {"/bin/sh", "-c", command.c_str(), nullptr};
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
  return pid;
}

struct WritingVerb {
  const char* name;
  std::string args;  ///< "DIR" stands for the scratch directory
};

std::vector<WritingVerb> writing_verbs(const test::ScratchDir& inputs) {
  const std::string run = quoted(test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv"));
  const std::string log = quoted(test::repo_path("data/sample/long/fault_at_60s_a.onboard.csv"));
  std::string healthy, faulty;  // the sample has healthy repeats only: two stand in as faulty
  for (int i = 0; i < 5; ++i)
    (i < 3 ? healthy : faulty) +=
        " " + quoted(test::repo_path("data/sample/repeats/healthy_0" + std::to_string(i) +
                                     ".tracking.csv"));
  const std::string manifest = inputs.write(
      "runs.csv", "file,fault_onset_s\n" +
                      test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv") + ",60\n");
  return {
      {"roc", "roc --runs " + quoted(manifest) +
                  " --period 10 --samples 20 --figures DIR/figs --out DIR/roc.csv"},
      {"detect",
       "detect --tracking " + run + " --period 5 --samples 30 --figures DIR/figs --out DIR/w.csv"},
      {"repeats", "repeats --healthy" + healthy + " --faulty" + faulty +
                      " --pose 0.2,-0.2,45 --samples 30 --figures DIR/figs --out DIR/r.csv"},
      {"bench",
       "bench --data " + quoted(test::repo_path("data/sample")) +
           " --out DIR/bench --levels minimal --speed-samples 4 --min-timing 0 --samples 10"
           " --detection-samples 4 --periods 10 --scaling none"},
      {"calibrate",
       "calibrate motion --tracking " + run + " --onboard " + log + " --out DIR/c.yaml"},
      {"track", "track --body epuck --tracking " + run + " --out DIR/t.csv"},
  };
}

TEST(Interrupts, LeaveTheDirectoryAsItWasAndNoChildRunning) {
  const int signals[] = {SIGINT, SIGTERM, SIGHUP};
  const int delays_ms[] = {30, 300, 1200};
  // Under the sanitizers (whose runs are ten times slower) one signal a verb, mid-run, and no
  // re-run: the three signals and the re-run are the Release suite's.
  const int tries = test::under_sanitizers() ? 1 : 3;
  const int first = test::under_sanitizers() ? 1 : 0;
  int interrupted = 0;
  const test::ScratchDir inputs;
  for (const WritingVerb& verb : writing_verbs(inputs)) {
    const test::ScratchDir dir;
    std::string args = verb.args;
    for (std::string::size_type p; (p = args.find("DIR")) != std::string::npos;)
      args.replace(p, 3, dir.path());
    std::ofstream(dir.file("keep.txt")) << "a file of the user's\n";
    const std::string before = test::tree_listing(dir.path());
    for (int k = first; k < first + tries; ++k) {
      const pid_t pid = start(args);
      std::this_thread::sleep_for(std::chrono::milliseconds(delays_ms[k]));
      ::kill(pid, signals[k]);
      int status = 0;
      ASSERT_EQ(::waitpid(pid, &status, 0), pid);
      if (WIFEXITED(status)) {
        // It finished before the signal: a whole result, nothing temporary. Start again clean.
        EXPECT_EQ(test::tree_listing(dir.path()).find(".tmp."), std::string::npos) << verb.name;
        for (const fs::directory_entry& e : fs::directory_iterator(dir.path()))
          if (e.path().filename() != "keep.txt") fs::remove_all(e.path());
        continue;
      }
      ++interrupted;
      EXPECT_EQ(WTERMSIG(status), signals[k]) << verb.name;
      EXPECT_EQ(test::tree_listing(dir.path()), before)
          << verb.name << " after " << delays_ms[k] << " ms";
      EXPECT_FALSE(process_running_with(dir.path())) << verb.name << ": a child still runs";
    }
    if (test::under_sanitizers()) continue;
    const auto again = test::run_foresight(args);
    EXPECT_EQ(again.exit_code, 0) << verb.name << ": " << again.err;
  }
  EXPECT_GE(interrupted, test::under_sanitizers() ? 3 : 6);  // most were caught mid-run
}

TEST(Interrupts, ASweepRunOfManyJobsEndsByTheSignalBetweenJobs) {
  const test::ScratchDir dir;
  std::string seeds = "[1";
  for (int k = 2; k <= 40; ++k) seeds += ", " + std::to_string(k);
  const std::string spec = dir.write(
      "s.yaml", "sweep: t\naxes:\n  samples: [5]\n  seed: " + seeds + "]\n  run:\n    - {file: " +
                    test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv") +
                    ", fault_onset_s: 60}\n");
  const std::string jobs = dir.file("jobs.jsonl"), results = dir.file("results");
  ASSERT_EQ(test::run_foresight("sweep plan " + quoted(spec) + " --out " + quoted(jobs)).exit_code,
            0);
  const auto results_in = [&] {
    std::size_t n = 0;
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(results, ec))
      n += e.path().filename() != "sweep.json" ? 1 : 0;
    return n;
  };
  for (const int sig : {SIGTERM, SIGINT, SIGHUP}) {
    fs::remove_all(results);
    const pid_t pid =
        start("sweep run " + quoted(jobs) + " --results " + quoted(results) + " --all");
    // Signalled once its first job is done (so its result is in place), mid-sweep.
    while (results_in() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ::kill(pid, sig);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status)) << "ran to its end after the signal " << sig;
    EXPECT_EQ(WTERMSIG(status), sig);
    EXPECT_LT(results_in(), 40u);
    EXPECT_EQ(test::tree_listing(results).find(".tmp"), std::string::npos);
    EXPECT_EQ(test::tree_listing(results).find("XXXXXX"), std::string::npos);
  }
}

TEST(Interrupts, AnOutputOverTheFileSizeLimitFailsAsAnErrorAndLeavesNothing) {
  // SIGXFSZ is ignored, so the write that crosses `ulimit -f` fails (EFBIG) and the run ends
  // like any failed write: exit 2, one line, its temporary removed.
  const test::ScratchDir dir, logs;
  const std::string before = test::tree_listing(dir.path());
  const std::string cmd =
      "ulimit -f 8; '" + std::string(FORESIGHT_CLI_PATH) + "' track --body epuck --tracking " +
      quoted(test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv")) + " --out " +
      quoted(dir.file("poses.csv")) + " 2>" + quoted(logs.file("err"));
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal";
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string err = test::read_file(logs.file("err"));
  EXPECT_NE(err.find("poses.csv: cannot write"), std::string::npos) << err;
  EXPECT_EQ(test::tree_listing(dir.path()), before);
}

}  // namespace
}  // namespace foresight
