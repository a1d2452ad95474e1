// Live detection (detect --follow, replay; live_detector.hpp, live_monitor.hpp,
// body_stream.hpp): a stream gives the windows, scores and flags of detect on the whole file,
// bit for bit; cut streams, vanishing bodies, bad and late lines, several bodies at once, a
// file still being written, SIGINT, and the refusals.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "foresight/detect/live_detector.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "foresight/track/body_stream.hpp"
#include "foresight/track/floor_track.hpp"
#include "foresight/track/motive_csv.hpp"
#include "support/test_support.hpp"

extern char** environ;

namespace foresight {
namespace {

using nlohmann::json;
using test::quoted;

const std::string kFlags = " --samples 20 --json";

std::vector<json> records(const std::string& out) {
  std::vector<json> r;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) r.push_back(json::parse(line));
  return r;
}

/// The window records of `body`, in order.
std::vector<json> windows_of(const std::vector<json>& recs, const std::string& body) {
  std::vector<json> w;
  for (const json& r : recs)
    if (r.at("event") == "window" && r.at("body") == body) w.push_back(r);
  return w;
}

const json& summary_of(const std::vector<json>& recs) {
  EXPECT_FALSE(recs.empty());
  EXPECT_EQ(recs.back().at("event"), "summary");
  return recs.back();
}

const json& summary_body(const json& summary, const std::string& name) {
  for (const json& b : summary.at("bodies"))
    if (b.at("body") == name) return b;
  ADD_FAILURE() << "no body " << name;
  return summary;
}

/// Every field of each window of `batch` (detect --json) is in the live record, equal: the
/// same bits, since JSON numbers are written to round trip.
void expect_same_windows(const json& batch, const std::vector<json>& live,
                         const std::string& what) {
  ASSERT_EQ(batch.size(), live.size()) << what;
  for (std::size_t i = 0; i < batch.size(); ++i)
    for (const auto& [key, value] : batch[i].items())
      EXPECT_EQ(live[i].at(key), value) << what << ": window " << i << ", " << key;
}

json batch_windows(const std::string& tracking, const std::string& flags = "") {
  const test::CommandResult r =
      test::run_foresight("detect --tracking " + quoted(tracking) + flags + kFlags);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return json::parse(r.out).at("windows");
}

/// The recorded long runs there are (the sample holds one; ../shared/data/recorded four, which
/// CI must have).
std::vector<std::string> long_runs() {
  std::vector<std::string> runs;
  for (const char* name : {"fault_at_60s_a", "fault_at_60s_b", "healthy_a", "healthy_b"}) {
    const std::string relative = std::string("long/") + name + ".tracking.csv";
    const std::string p = test::recorded(relative);
    if (test::data_present(p, "the recorded " + relative)) runs.push_back(p);
  }
  return runs;
}

/// The floor pose of body "epuck" at each tracked frame of a Motive export.
std::vector<std::pair<double, Pose2>> floor_frames(const std::string& motive_file) {
  const MotiveTake take = read_motive_csv(motive_file);
  std::vector<std::pair<double, Pose2>> frames;
  for (const TrackedSample& s : find_body(take, "epuck").samples) {
    Pose2 p;
    if (floor_pose(s, UpAxis::y, p)) frames.emplace_back(s.t_s, p);
  }
  return frames;
}

std::string frame_line(double t_s, const std::string& body, const Pose2& p) {
  char b[160];
  std::snprintf(b, sizeof b, "%.17g,%s,%.17g,%.17g,%.17g\n", t_s, body.c_str(), p.x_m, p.y_m,
                p.theta_rad);
  return b;
}

std::string frame_lines(const std::vector<std::pair<double, Pose2>>& frames,
                        const std::string& body) {
  std::string s = std::string(kFrameLinesHeader) + "\n";
  for (const auto& [t, p] : frames) s += frame_line(t, body, p);
  return s;
}

std::string feed_file(const std::string& path) { return "cat " + quoted(path); }

TEST(LiveDetection, StreamingEqualsBatchOnTheRecordedLongRuns) {
  for (const std::string& run : long_runs()) {
    const json batch = batch_windows(run);
    const test::CommandResult live =
        test::run_foresight_fed("FORESIGHT replay --tracking " + quoted(run) + " --rate 100000",
                                "detect --follow --tracking -" + kFlags);
    ASSERT_EQ(live.exit_code, 0) << live.err;
    const std::vector<json> recs = records(live.out);
    const std::vector<json> w = windows_of(recs, "epuck");
    expect_same_windows(batch, w, run);
    for (const json& x : w) {
      EXPECT_GT(x.at("decided_at_s").get<double>(), 1.7e9);  // wall clock, Unix seconds
      EXPECT_GE(x.at("verdict_latency_s").get<double>(), 0.0);
    }
    const json& s = summary_of(recs);
    EXPECT_EQ(s.at("ended_by"), "end of input");
    EXPECT_EQ(s.at("bad_lines"), 0);
    const json& b = summary_body(s, "epuck");
    EXPECT_EQ(b.at("windows"), int(batch.size()));
    EXPECT_FALSE(b.at("lost"));
  }
}

TEST(LiveDetection, ACutStreamReportsItsUnfinishedLineAndKeepsTheWindowsBefore) {
  const test::ScratchDir dir;
  const std::string whole =
      test::read_file(test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv"));
  // Cut in the middle of the frame line at about 65 s (a Motive row: Frame, Time, ...).
  const std::size_t row = whole.find("\n7800,");
  ASSERT_NE(row, std::string::npos);
  const std::size_t cut = row + 1 + 20;
  const std::string cut_file = dir.write("cut.csv", whole.substr(0, cut));
  const std::string complete = dir.write("complete.csv", whole.substr(0, row + 1));
  const test::CommandResult live =
      test::run_foresight_fed(feed_file(cut_file), "detect --follow --tracking -" + kFlags);
  ASSERT_EQ(live.exit_code, 0) << live.err;
  EXPECT_NE(live.err.find("stdin:"), std::string::npos) << live.err;
  EXPECT_NE(live.err.find("the stream ended inside a line (20 bytes"), std::string::npos)
      << live.err;
  const std::vector<json> recs = records(live.out);
  EXPECT_EQ(summary_of(recs).at("bad_lines"), 1);
  // The windows of the recording up to its last whole line.
  expect_same_windows(batch_windows(complete), windows_of(recs, "epuck"), "cut");
  // Read as a file (not followed), the cut is refused.
  test::expect_refused(test::run_foresight("detect --tracking " + quoted(cut_file) + kFlags),
                       "cut.csv");
}

TEST(LiveDetection, ABodyThatVanishesIsLostNotFaulty) {
  const test::ScratchDir dir;
  const auto frames = floor_frames(test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv"));
  const double t_first = frames.front().first;
  std::string stream = std::string(kFrameLinesHeader) + "\n";
  for (const auto& [t, p] : frames) {
    stream += frame_line(t, "stays", p);
    if (t < t_first + 45.0) stream += frame_line(t, "vanishes", p);
  }
  const std::string file = dir.write("two.csv", stream);
  const test::CommandResult live =
      test::run_foresight_fed(feed_file(file), "detect --follow --tracking - --body all" + kFlags);
  ASSERT_EQ(live.exit_code, 0) << live.err;
  EXPECT_NE(live.err.find("body 'vanishes' lost"), std::string::npos) << live.err;
  const std::vector<json> recs = records(live.out);
  int lost_records = 0;
  for (const json& r : recs) {
    if (r.at("event") != "lost") continue;
    ++lost_records;
    EXPECT_EQ(r.at("body"), "vanishes");
    EXPECT_NEAR(r.at("last_frame_s").get<double>(), t_first + 45.0, 0.01);
    // Found lost within --lost-after (2 s) of the stream's clock, and not before.
    EXPECT_GT(r.at("stream_s").get<double>(), r.at("last_frame_s").get<double>() + 2.0);
    EXPECT_LT(r.at("stream_s").get<double>(), r.at("last_frame_s").get<double>() + 2.1);
  }
  EXPECT_EQ(lost_records, 1);
  const json& s = summary_of(recs);
  const json& gone = summary_body(s, "vanishes");
  EXPECT_TRUE(gone.at("lost"));
  EXPECT_FALSE(gone.at("fault"));
  EXPECT_EQ(gone.at("windows"), 4);  // 0-40 s; the one over 40-50 s runs past its last frame
  const json& stays = summary_body(s, "stays");
  EXPECT_FALSE(stays.at("lost"));
  EXPECT_TRUE(stays.at("fault"));  // the run's fault at 60 s
}

TEST(LiveDetection, FourBodiesInterleavedGiveEachBodyItsOwnBatchWindows) {
  const test::ScratchDir dir;
  const std::vector<std::string> runs = long_runs();
  // Four bodies from the recorded runs, renamed; a run used again is shifted in time, so that
  // no two bodies have frames at the same times.
  std::vector<std::pair<double, std::string>> lines;  // (time, frame line)
  std::vector<std::string> alone;                     // each body's own frame-lines file
  for (int k = 0; k < 4; ++k) {
    const std::string name = "robot" + std::to_string(k);
    auto frames = floor_frames(runs[k % runs.size()]);
    for (auto& [t, p] : frames) t += 0.37 * double(k / int(runs.size()));
    for (const auto& [t, p] : frames) lines.emplace_back(t, frame_line(t, name, p));
    alone.push_back(dir.write(name + ".csv", frame_lines(frames, name)));
  }
  std::stable_sort(lines.begin(), lines.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::string stream = std::string(kFrameLinesHeader) + "\n";
  for (const auto& l : lines) stream += l.second;
  const std::string file = dir.write("four.csv", stream);
  const test::CommandResult live =
      test::run_foresight_fed("FORESIGHT replay --tracking " + quoted(file) + " --rate 100000",
                              "detect --follow --tracking - --body all" + kFlags);
  ASSERT_EQ(live.exit_code, 0) << live.err;
  const std::vector<json> recs = records(live.out);
  for (int k = 0; k < 4; ++k) {
    const std::string name = "robot" + std::to_string(k);
    const json batch = batch_windows(alone[k], " --body " + name);
    expect_same_windows(batch, windows_of(recs, name), name);
    if (k < int(runs.size()))  // the frame lines of a Motive export are that export
      expect_same_windows(batch_windows(runs[k]), windows_of(recs, name), name + " (Motive)");
  }
  EXPECT_EQ(summary_of(recs).at("bodies").size(), 4u);
}

TEST(LiveDetection, BadLinesAreCountedReportedAndSkipped) {
  const test::ScratchDir dir;
  const auto frames = floor_frames(test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv"));
  const std::string clean = dir.write("clean.csv", frame_lines(frames, "epuck"));
  std::string noisy = std::string(kFrameLinesHeader) + "\n";
  for (std::size_t i = 0; i < frames.size(); ++i) {
    noisy += frame_line(frames[i].first, "epuck", frames[i].second);
    if (i == 100) noisy += "garbage\n";
    if (i == 200) noisy += "1.5,epuck,nan,0,0\n";
    if (i == 300) noisy += frame_line(frames[i].first, "epuck", frames[i].second);  // again
    if (i == 400) noisy += frame_line(frames[i - 50].first, "epuck", frames[i - 50].second);
  }
  const std::string file = dir.write("noisy.csv", noisy);
  const test::CommandResult live =
      test::run_foresight_fed(feed_file(file), "detect --follow --tracking -" + kFlags);
  ASSERT_EQ(live.exit_code, 0) << live.err;
  EXPECT_NE(live.err.find("stdin:103: row has 1 fields, expected 5"), std::string::npos)
      << live.err;
  EXPECT_NE(live.err.find("(line skipped)"), std::string::npos);
  EXPECT_NE(live.err.find("is not after its previous one"), std::string::npos);
  const std::vector<json> recs = records(live.out);
  const json& s = summary_of(recs);
  EXPECT_EQ(s.at("bad_lines"), 2);
  EXPECT_EQ(s.at("dropped_frames"), 2);  // the duplicate and the late frame
  expect_same_windows(batch_windows(clean), windows_of(recs, "epuck"), "noisy");

  // A stream that has become nothing but bad lines is given up.
  std::string broken = std::string(kFrameLinesHeader) + "\n";
  for (int i = 0; i < 150; ++i) broken += "no,frame\n";
  const test::CommandResult gone = test::run_foresight_fed(
      feed_file(dir.write("broken.csv", broken)), "detect --follow --tracking -" + kFlags);
  EXPECT_EQ(gone.exit_code, 2);
  EXPECT_NE(gone.err.find("100 bad lines in a row"), std::string::npos) << gone.err;
}

/// Starts `command` (shell words; `exec`ed, so its pid is the command's), its stdout and stderr
/// into files.
pid_t start(const std::string& command, const std::string& out, const std::string& err) {
  const std::string sh = "exec " + command + " >" + quoted(out) + " 2>" + quoted(err);
  const char* argv[] = {"/bin/sh", "-c", sh.c_str(), nullptr};
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
  return pid;
}

/// Waits (up to 60 s) until `file` holds at least `n` lines.
bool wait_for_lines(const std::string& file, std::size_t n) {
  for (int i = 0; i < 6000; ++i) {
    const std::string s = test::read_file(file);
    if (std::size_t(std::count(s.begin(), s.end(), '\n')) >= n) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

/// Sends SIGINT to `pid` (a run its writer `fd` feeds), waits for it, closes `fd`, and expects
/// it to have ended by itself with exit status 0 (`err`: its stderr file).
void interrupt_expecting_exit_zero(pid_t pid, int fd, const std::string& err) {
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ::close(fd);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0) << test::read_file(err);
}

TEST(LiveDetection, SigintEndsTheRunWithItsSummaryAndExitZero) {
  const test::ScratchDir dir;
  const std::string fifo = dir.file("stream");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string cli = quoted(FORESIGHT_CLI_PATH);
  const pid_t pid = start(cli + " detect --follow --tracking " + quoted(fifo) + kFlags,
                          dir.file("out"), dir.file("err"));
  // The writer: the first 35 s of the run at once, then it stays open and silent.
  const std::string whole =
      test::read_file(test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv"));
  const int fd = ::open(fifo.c_str(), O_WRONLY);
  ASSERT_GE(fd, 0);
  const std::string part = whole.substr(0, whole.find("\n4200,") + 1);
  ASSERT_EQ(::write(fd, part.data(), part.size()), ssize_t(part.size()));
  ASSERT_TRUE(wait_for_lines(dir.file("out"), 3)) << test::read_file(dir.file("err"));
  interrupt_expecting_exit_zero(pid, fd, dir.file("err"));
  const std::vector<json> recs = records(test::read_file(dir.file("out")));
  const json& s = summary_of(recs);
  EXPECT_EQ(s.at("ended_by"), "signal");
  EXPECT_EQ(windows_of(recs, "epuck").size(), 3u);  // 0-10, 10-20, 20-30 s
  EXPECT_EQ(summary_body(s, "epuck").at("windows"), 3);
}

// Issue 29: a signal before the stream's first line gave "not a stream of tracked frames".
TEST(LiveDetection, ASignalBeforeTheFirstLineGivesTheSummary) {
  const test::ScratchDir dir;
  const std::string fifo = dir.file("stream");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const pid_t pid = start(quoted(FORESIGHT_CLI_PATH) + " detect --follow --tracking " +
                              quoted(fifo) + " --body epuck" + kFlags,
                          dir.file("out"), dir.file("err"));
  // The writer's open returns once the command has opened the FIFO (its handlers are set by
  // then); it writes nothing.
  const int fd = ::open(fifo.c_str(), O_WRONLY);
  ASSERT_GE(fd, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  interrupt_expecting_exit_zero(pid, fd, dir.file("err"));
  EXPECT_EQ(test::read_file(dir.file("err")).find("not a stream"), std::string::npos);
  const std::vector<json> recs = records(test::read_file(dir.file("out")));
  ASSERT_EQ(recs.size(), 1u);
  const json& s = summary_of(recs);
  EXPECT_EQ(s.at("ended_by"), "signal");
  EXPECT_EQ(s.at("format"), "none");
  EXPECT_EQ(summary_body(s, "epuck").at("frames"), 0);
}

TEST(LiveDetection, AFileStillBeingWrittenIsFollowedUntilItGoesQuiet) {
  const test::ScratchDir dir;
  const std::string source = test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv");
  const std::string whole = test::read_file(source);
  const std::string growing = dir.file("growing.csv");
  std::ofstream(growing) << whole.substr(0, 4096);
  const pid_t pid = start(quoted(FORESIGHT_CLI_PATH) + " detect --follow --quiet 3 --tracking " +
                              quoted(growing) + kFlags,
                          dir.file("out"), dir.file("err"));
  // A recorder appending a chunk every 20 ms, cutting lines anywhere.
  for (std::size_t at = 4096; at < whole.size(); at += 64 * 1024) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::ofstream(growing, std::ios::app) << whole.substr(at, 64 * 1024);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << test::read_file(dir.file("err"));
  const std::vector<json> recs = records(test::read_file(dir.file("out")));
  EXPECT_EQ(summary_of(recs).at("bad_lines"), 0);
  expect_same_windows(batch_windows(source), windows_of(recs, "epuck"), "growing file");
}

TEST(LiveDetection, RefusesBadStreamsAndFlagsInOneLine) {
  const test::ScratchDir dir;
  const std::string run = quoted(test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv"));
  const std::string other = dir.write("other.txt", "hello\n1,2,3\n");
  test::expect_refused(
      test::run_foresight_fed(feed_file(other), "detect --follow --tracking -" + kFlags),
      "stdin:1: not a stream of tracked frames");
  test::expect_refused(test::run_foresight("detect --follow --tracking " + run +
                                           " --body epuck --body epuck" + kFlags),
                       "'epuck' is named twice");
  test::expect_refused(
      test::run_foresight("detect --follow --tracking " + run + " --body all --body x" + kFlags),
      "--body all");
  test::expect_refused(
      test::run_foresight("detect --follow --tracking " + run + " --body nobody" + kFlags),
      "no rigid body named 'nobody'");
  test::expect_refused(
      test::run_foresight("detect --tracking " + run + " --body a --body b" + kFlags), "--body");
  test::expect_refused(test::run_foresight("detect --follow --tracking " + run + " --out " +
                                           quoted(dir.file("w.csv")) + kFlags),
                       "--follow");
  EXPECT_FALSE(std::ifstream(dir.file("w.csv")).good());
  for (const char* quiet : {"0", "-1", "nan"})
    test::expect_refused(
        test::run_foresight("detect --follow --tracking " + run + " --quiet " + quiet + kFlags),
        "--quiet");
  for (const char* rate : {"0", "-2", "nan", "inf"})
    test::expect_refused(test::run_foresight("replay --tracking " + run + " --rate " + rate),
                         "--rate");
  test::expect_refused(test::run_foresight("replay --tracking " + quoted(other)),
                       "other.txt:1: not a tracking file");
}

TEST(LiveDetection, ReplayWritesTheFileAsItIsAtItsRate) {
  const std::string run = test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv");
  const test::ScratchDir dir;
  // The first 1.5 s of the run at twice real time: about 0.75 s.
  const std::string whole = test::read_file(run);
  const std::string head = dir.write("head.csv", whole.substr(0, whole.find("\n180,") + 1));
  const auto t0 = std::chrono::steady_clock::now();
  const test::CommandResult r =
      test::run_foresight("replay --tracking " + quoted(head) + " --rate 2");
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, test::read_file(head));
  EXPECT_GE(took, 0.7);  // never faster than asked (slower only by the machine's load)
}

// The library's frame-by-frame detector gives what rescore() gives on its windows: the
// smoothed distances, scores and flags are computed as each window closes, the same way.
TEST(LiveDetector, ScoresEachWindowAsRescoreScoresTheWholeRun) {
  const Scene scene = load_scene(SceneFiles{});
  const auto sim = make_simulator(scene);
  DetectorSettings s;
  s.samples = 20;
  s.period_s = 5.0;
  s.smooth_windows = 4;
  s.score = DetectionScore::smoothed;
  s.threshold = 0.02;
  const RobotTrack track =
      load_robot_track(test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv"), "epuck",
                       UpAxis::y, scene.calibration.tracking);
  LiveDetector live(*sim, s, "track");
  std::vector<DetectionWindow> closed;
  // A gap of 2.5 s (beyond max_gap_s) around t = 30 s skips the two windows that end and
  // start there.
  for (std::size_t i = 0; i < track.size(); ++i)
    if (track.t_s[i] < 29.0 || track.t_s[i] > 31.5)
      live.add_frame(track.t_s[i], track.pose[i], closed);
  live.finish(closed);
  ASSERT_EQ(closed.size(), 24u);
  DetectionRun run;
  run.windows = closed;
  rescore(run, s.smooth_windows, s.score, s.threshold);
  int skipped = 0;
  for (std::size_t i = 0; i < closed.size(); ++i) {
    skipped += closed[i].skipped ? 1 : 0;
    EXPECT_EQ(test::double_bits(closed[i].smoothed_m), test::double_bits(run.windows[i].smoothed_m))
        << i;
    EXPECT_EQ(test::double_bits(closed[i].score), test::double_bits(run.windows[i].score)) << i;
    EXPECT_EQ(closed[i].fault, run.windows[i].fault) << i;
  }
  EXPECT_EQ(skipped, 2);
  EXPECT_EQ(live.first_alarm_s(), run.first_alarm_s);
  EXPECT_GT(live.fault_windows(), 0);
}

// A stream of any length: an hour of frames through a pipe needs no more memory than five
// minutes (the frames are let go as the windows close).
TEST(LiveDetection, AnHourOfStreamNeedsNoMoreMemoryThanFiveMinutes) {
  if (test::under_sanitizers())
    GTEST_SKIP() << "the sanitizers' shadow memory and quarantine grow with the work done";
  const auto peak_kib = [](int seconds) {
    const test::ScratchDir dir;
    // A robot circling slowly, as frame lines at 120 Hz, straight into the pipe.
    const std::string producer =
        "awk 'BEGIN { print \"" + std::string(kFrameLinesHeader) + "\"; for (i = 0; i < " +
        std::to_string(seconds * 120) +
        "; i++) { t = i / 120; printf \"%.6f,epuck,%.6f,%.6f,%.6f\\n\", t, 0.1 * cos(t / 10), "
        "0.1 * sin(t / 10), t / 10 + 1.5708 } }'";
    const std::string sh = producer + " | exec " + quoted(FORESIGHT_CLI_PATH) +
                           " detect --follow --tracking - --period 20 --samples 10 --json >" +
                           quoted(dir.file("out")) + " 2>/dev/null";
    const char* argv[] = {"/bin/sh", "-c", sh.c_str(), nullptr};
    pid_t pid = 0;
    EXPECT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
    int status = 0;
    struct rusage usage {};
    EXPECT_EQ(::wait4(pid, &status, 0, &usage), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    const std::vector<json> recs = records(test::read_file(dir.file("out")));
    EXPECT_EQ(summary_body(summary_of(recs), "epuck").at("frames"), seconds * 120);
    return long(usage.ru_maxrss);
  };
  const long five_minutes = peak_kib(300), hour = peak_kib(3600);
  // Holding the hour's 432 000 frames would take some 14 MB more.
  EXPECT_LT(hour, five_minutes + 2048) << "5 min: " << five_minutes << " KiB, 1 h: " << hour;
}

}  // namespace
}  // namespace foresight
