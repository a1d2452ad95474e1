// Bounds derived from the run, not from one bad number in it (issue 29): a frame far beyond the
// rest, an absurd --start, a tiny replay --rate, an overlong line or a clock before 0 in a live
// stream, and a --max-gap the spread verbs took that detect refuses. Each case asserts the
// promise: refused in one line with exit 2 under a memory and time limit, or skipped once with
// the same windows, bit for bit, as the run without the bad line.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "foresight/detect/live_detector.hpp"
#include "foresight/predict/forecast_score.hpp"
#include "foresight/track/body_stream.hpp"
#include "support/test_support.hpp"

namespace foresight::run_bounds_test {
namespace {

using nlohmann::json;
using test::quoted;

const std::string kFlags = " --samples 10 --json";

/// Frame lines of a robot circling slowly, at 100 Hz from `from_s` for `seconds`.
std::string circling(double from_s, double seconds, const std::string& body = "epuck") {
  std::string s;
  char b[160];
  for (int i = 0; i < int(std::lround(seconds * 100.0)); ++i) {
    const double t = from_s + i / 100.0;
    std::snprintf(b, sizeof b, "%.6f,%s,%.6f,%.6f,%.6f\n", t, body.c_str(),
                  0.1 * std::cos(t / 10.0), 0.1 * std::sin(t / 10.0), t / 10.0 + 1.5708);
    s += b;
  }
  return s;
}

std::string header() { return std::string(kFrameLinesHeader) + "\n"; }

std::vector<json> records(const std::string& out) {
  std::vector<json> r;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) r.push_back(json::parse(line));
  return r;
}

std::vector<json> live_windows(const std::vector<json>& recs) {
  std::vector<json> w;
  for (const json& r : recs)
    if (r.at("event") == "window") w.push_back(r);
  return w;
}

std::size_t events(const std::vector<json>& recs, const std::string& kind) {
  std::size_t n = 0;
  for (const json& r : recs) n += r.at("event") == kind ? 1 : 0;
  return n;
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

/// The batch windows of `file`, each field of which a live record must hold, equal.
void expect_batch_windows(const std::string& file, const std::vector<json>& live) {
  const test::CommandResult r = test::run_foresight("detect --tracking " + quoted(file) + kFlags);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json batch = json::parse(r.out).at("windows");
  ASSERT_EQ(batch.size(), live.size());
  for (std::size_t i = 0; i < batch.size(); ++i)
    for (const auto& [key, value] : batch[i].items())
      EXPECT_EQ(live[i].at(key), value) << "window " << i << ", " << key;
}

/// Runs the command with `args` under a 1.5 GB address-space limit (not under the sanitizers,
/// whose shadow memory needs more) and a 120 s timeout: a run that would make every window up to
/// a far frame fails here instead of finishing.
test::CommandResult bounded(const std::string& args, const std::string& stdin_file = "") {
  const test::ScratchDir dir;
  const std::string limit = test::under_sanitizers() ? "" : "ulimit -v 1500000; ";
  const std::string cmd = limit + "exec timeout 120 " + quoted(FORESIGHT_CLI_PATH) + " " + args +
                          (stdin_file.empty() ? "" : " <" + quoted(stdin_file)) + " >" +
                          quoted(dir.file("out")) + " 2>" + quoted(dir.file("err"));
  const int status = std::system(cmd.c_str());
  test::CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = test::read_file(dir.file("out"));
  r.err = test::read_file(dir.file("err"));
  return r;
}

TEST(RunBounds, AFrameFarBeyondTheRestIsRefusedInBatchAndDroppedOnceLive) {
  const test::ScratchDir dir;
  const std::string clean = dir.write("clean.csv", header() + circling(0.0, 40.0));
  const std::string far_line = "1e12,epuck,0.1,0,0\n";
  const std::string before = circling(0.0, 30.0), after = circling(30.0, 10.0);
  const std::string far = dir.write("far.csv", header() + before + far_line + after);

  // Batch: one line naming the file, exit 2, in bounded memory and time (it made the 1e11
  // windows up to the frame, gigabytes).
  test::expect_refused(bounded("detect --tracking " + quoted(far) + kFlags),
                       far + ": frame at t = 1e+12 s is 1e+11 windows after the start");

  // Live: the frame is dropped once, as a bad line, and the windows are those of the run without
  // it, bit for bit; the body is never lost (the clock did not jump with the refused frame).
  const test::CommandResult live = bounded("detect --follow --tracking -" + kFlags, far);
  ASSERT_EQ(live.exit_code, 0) << live.err;
  EXPECT_EQ(occurrences(live.err, "stdin:3002: body 'epuck': frame at t = 1e+12 s"), 1u)
      << live.err;
  EXPECT_EQ(occurrences(live.err, "dropped"), 1u) << live.err;
  const std::vector<json> recs = records(live.out);
  EXPECT_EQ(recs.back().at("dropped_frames"), 1);
  EXPECT_EQ(events(recs, "lost"), 0u);
  expect_batch_windows(clean, live_windows(recs));

  // A long gap the frames do bound is still a gap: its windows are there, skipped.
  const std::string gap =
      dir.write("gap.csv", header() + circling(0.0, 30.0) + circling(200.0, 20.0));
  const test::CommandResult r = bounded("detect --tracking " + quoted(gap) + kFlags);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out).at("windows").size(), 21u);  // 0-10 ... 200-210 s
}

TEST(RunBounds, AStartFarBeforeTheFramesIsRefusedInOneLine) {
  const test::ScratchDir dir;
  const std::string run = dir.write("run.csv", header() + circling(0.0, 25.0));
  for (const char* start : {"-1e300", "-1e9", "-200000"}) {
    test::expect_refused(bounded("detect --tracking " + quoted(run) + " --start=" + start + kFlags),
                         "--start: is ");
    test::expect_refused(
        bounded(std::string("detect --follow --tracking - --start=") + start + kFlags, run),
        "windows before the first frame");
  }
  // Within the bound: the windows before the first frame are there, skipped.
  const test::CommandResult r =
      bounded("detect --tracking " + quoted(run) + " --start=-50" + kFlags);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json w = json::parse(r.out).at("windows");
  ASSERT_EQ(w.size(), 7u);  // -50 ... 20 s
  EXPECT_EQ(w.at(0).at("t0_s"), -50.0);
}

TEST(RunBounds, TheWindowBoundGrowsWithTheFrames) {
  // The library's rule: kWindowAllowance and kWindowsPerFrame a frame, whatever the clock.
  EXPECT_EQ(LiveDetector::max_windows(0), LiveDetector::kWindowAllowance);
  EXPECT_EQ(LiveDetector::max_windows(1000),
            LiveDetector::kWindowAllowance + 1000 * LiveDetector::kWindowsPerFrame);
}

TEST(RunBounds, ATinyReplayRateIsRefusedOrWaitedForNotOverflowed) {
  const test::ScratchDir dir;
  const std::string run = dir.write("run.csv", header() + "0,epuck,0,0,0\n1e9,epuck,0,0,0\n");
  for (const char* rate : {"1e-7", "1e-300", "5e-324"})
    test::expect_refused(
        test::run_foresight("replay --tracking " + quoted(run) + " --rate " + rate),
        "--rate: must be a positive factor of real time, in [1e-6, 1e6]");
  // The second row is due 1e15 s after the first: it is waited for (the run is ended by its
  // timeout), not written at once as an overflowed sleep wrote it.
  const std::string cmd = "timeout 2 " + quoted(FORESIGHT_CLI_PATH) + " replay --tracking " +
                          quoted(run) + " --rate 1e-6 >" + quoted(dir.file("out"));
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 124);  // timeout's status: still waiting
  EXPECT_EQ(test::read_file(dir.file("out")), header() + "0,epuck,0,0,0\n");
}

TEST(RunBounds, AnOverlongLineInALiveStreamIsSkippedOnce) {
  const test::ScratchDir dir;
  const std::string clean = dir.write("clean.csv", header() + circling(0.0, 25.0));
  const std::string overlong(std::size_t(2) << 20, 'x');
  const std::string noisy = dir.write(
      "noisy.csv", header() + circling(0.0, 10.0) + overlong + "\n" + circling(10.0, 15.0));
  const test::CommandResult live = bounded("detect --follow --tracking -" + kFlags, noisy);
  ASSERT_EQ(live.exit_code, 0) << live.err;
  EXPECT_EQ(occurrences(live.err, "line longer than 1 MiB"), 1u) << live.err.substr(0, 2000);
  EXPECT_NE(live.err.find("stdin:1002: line longer than 1 MiB: not a text export (line skipped)"),
            std::string::npos)
      << live.err.substr(0, 2000);
  const std::vector<json> recs = records(live.out);
  EXPECT_EQ(recs.back().at("bad_lines"), 1);
  expect_batch_windows(clean, live_windows(recs));
  // A file is not a stream: there the line is refused, in one line.
  test::expect_refused(test::run_foresight("detect --tracking " + quoted(noisy) + kFlags),
                       "noisy.csv:1002: line longer than 1 MiB");
}

TEST(RunBounds, AStreamWhoseClockStartsBeforeZeroDoesNotLoseItsBody) {
  const test::ScratchDir dir;
  const std::string run = dir.write("early.csv", header() + circling(-10.0, 25.0));
  const test::CommandResult live = bounded("detect --follow --tracking -" + kFlags, run);
  ASSERT_EQ(live.exit_code, 0) << live.err;
  const std::vector<json> recs = records(live.out);
  EXPECT_EQ(events(recs, "lost"), 0u);
  EXPECT_EQ(events(recs, "found"), 0u);
  EXPECT_EQ(live.err.find("lost"), std::string::npos) << live.err.substr(0, 2000);
  expect_batch_windows(run, live_windows(recs));
  // A body that does go quiet before 0, while another is tracked, is still found lost, once.
  std::string quiet = header();
  const std::string a = circling(-30.0, 5.0) + circling(-20.0, 25.0);
  const std::string b = circling(-30.0, 35.0, "other");
  // Interleaved by time (each line is 100 Hz, so merging by line keeps the stream's order).
  std::istringstream as(a), bs(b);
  std::string la, lb;
  std::getline(as, la);
  while (std::getline(bs, lb)) {
    if (!la.empty() && la.substr(0, la.find(',')) == lb.substr(0, lb.find(','))) {
      quiet += la + "\n";
      if (!std::getline(as, la)) la.clear();
    }
    quiet += lb + "\n";
  }
  dir.write("quiet.csv", quiet);
  const std::vector<json> q =
      records(bounded("detect --follow --tracking -" + kFlags, dir.file("quiet.csv")).out);
  EXPECT_EQ(events(q, "lost"), 1u);
  EXPECT_EQ(events(q, "found"), 1u);
}

TEST(RunBounds, ControlCharactersInBodyNamesAreRefusedAndShownEscaped) {
  const test::ScratchDir dir;
  const std::string escape =
      dir.write("escape.csv", header() + circling(0.0, 12.0) +
                                  "12.5,ep\x1b]0;owned\x07uck,0.1,0,0\n" + circling(12.51, 12.0));
  const test::CommandResult live = bounded("detect --follow --tracking -" + kFlags, escape);
  ASSERT_EQ(live.exit_code, 0) << live.err;
  EXPECT_EQ(live.err.find('\x1b'), std::string::npos);
  EXPECT_EQ(live.out.find('\x1b'), std::string::npos);
  EXPECT_NE(live.err.find("stdin:1202: body name 'ep\\x1b]0;owned\\x07uck' holds a control "
                          "character (line skipped)"),
            std::string::npos)
      << live.err.substr(0, 2000);
  EXPECT_EQ(records(live.out).back().at("bodies").size(), 1u);  // epuck alone
  // Named on the command line, and quoted back in a message: escaped, in one line.
  const test::CommandResult named =
      test::run_foresight("detect --follow --tracking " + quoted(escape) +
                          " --body \"$(printf 'a\\033[2Jb')\"" + kFlags);
  test::expect_refused(named, "--body: 'a\\x1b[2Jb' holds a control character");
  const test::CommandResult batch =
      test::run_foresight("detect --tracking " + quoted(escape) + kFlags);
  test::expect_refused(batch, "holds a control character");
  EXPECT_EQ(batch.err.find('\x1b'), std::string::npos);
}

TEST(RunBounds, TheSpreadVerbsRefuseTheMaxGapDetectRefuses) {
  const test::ScratchDir dir;
  const std::string repeat = quoted(test::repo_path("data/sample/repeats/healthy_00.tracking.csv"));
  for (const char* gap : {"nan", "-1", "inf", "-inf"}) {
    const std::string flag = std::string(" --max-gap=") + gap;
    test::expect_refused(test::run_foresight("detect --tracking " + repeat + flag), "--max-gap");
    test::expect_refused(
        test::run_foresight("evaluate spread --samples 3 --repeats " + repeat + flag),
        "--max-gap: must be a finite number of seconds >= 0");
    test::expect_refused(test::run_foresight("calibrate spread --samples 3 --repeats " + repeat +
                                             flag + " --out " + quoted(dir.file("c.yaml"))),
                         "--max-gap: must be a finite number of seconds >= 0");
    EXPECT_FALSE(std::filesystem::exists(dir.file("c.yaml")));
  }
}

TEST(RunBounds, TheEnergyScoresPairwiseMeanIsExactUpToItsLimitAndBoundedBeyond) {
  const auto points = [](std::size_t n, std::vector<double>& x, std::vector<double>& y) {
    x.resize(n);
    y.resize(n);
    for (std::size_t i = 0; i < n; ++i) {  // a deterministic cloud, no two points alike
      x[i] = std::sin(double(i) * 12.9898) * 0.05;
      y[i] = std::cos(double(i) * 78.233) * 0.03;
    }
  };
  const auto every_pair = [](const std::vector<double>& x, const std::vector<double>& y) {
    double sum = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i)
      for (std::size_t j = i + 1; j < x.size(); ++j) sum += std::hypot(x[i] - x[j], y[i] - y[j]);
    return sum;
  };
  std::vector<double> x, y;
  // Up to the limit: the exact mean, the bits of sum / (n (n - 1) / 2) over every pair in order.
  for (const std::size_t n : {std::size_t(3), std::size_t(100), kExactEnergyScoreSamples}) {
    points(n, x, y);
    const double nn = double(n);
    EXPECT_EQ(test::double_bits(mean_pairwise_distance_m(x, y)),
              test::double_bits(2.0 * (every_pair(x, y) / (nn * (nn - 1.0)))))
        << n;
  }
  // Beyond: an estimate from about kEnergyScorePairs pairs, close to the exact mean.
  points(6000, x, y);
  const double exact = every_pair(x, y) / (6000.0 * 5999.0 / 2.0);
  EXPECT_NEAR(mean_pairwise_distance_m(x, y), exact, 0.01 * exact);
}

}  // namespace
}  // namespace foresight::run_bounds_test
