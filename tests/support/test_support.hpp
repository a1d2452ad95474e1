#pragma once
// Helpers shared by the tests: paths to the shipped sample data, a scratch directory, a way to
// run the built `foresight` command and capture what it printed, the checks of a refusal, and
// the bits of a double.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "foresight/control/controller.hpp"
#include "foresight/core/error.hpp"
#include "foresight/model/scene.hpp"
#include "foresight/predict/predictor.hpp"
#include "foresight/track/tracked_pose.hpp"

namespace foresight::test {

/// Whether this build runs under AddressSanitizer (scripts/test's second part).
constexpr bool under_sanitizers() {
#if defined(__SANITIZE_ADDRESS__)
  return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return true;
#else
  return false;
#endif
#else
  return false;
#endif
}

/// Opens a statistical test: one that checks a rate or a recovery over thousands of rollouts or
/// several fits (seconds in Release, minutes under the sanitizers). It runs in the Release suite
/// and skips itself under the sanitizers, where cheaper tests run the same code (the fits, the
/// rollouts, the detector) on fewer windows.
#define FORESIGHT_STATISTICAL_TEST()         \
  if (::foresight::test::under_sanitizers()) \
  GTEST_SKIP() << "statistical: run by the Release suite, skipped under the sanitizers"

/// Absolute path of a file in the repository (e.g. "data/sample/ir_sweep.csv").
std::string repo_path(const std::string& relative);
/// Absolute path under ../shared, or "" when it is absent (tests then FORESIGHT_REQUIRE_DATA).
std::string shared_path(const std::string& relative);

/// A recorded file from data/sample, else from ../shared/data/recorded, else "".
std::string recorded(const std::string& relative);

/// Whether the suite runs in CI: the environment has CI=true (as .ci/run sets it).
bool in_ci();

/// Whether `path` (from shared_path or recorded) names a data set that is there. When it is ""
/// in CI, it adds a failure naming `what` (CI must have every data set); outside CI it says
/// nothing (the caller skips, or makes do with the data sets there are).
bool data_present(const std::string& path, const std::string& what);

/// Ends the test (or a fixture's SetUp) when `path` (from shared_path or recorded) is "": in CI
/// a failure naming `what`, elsewhere a skip saying that `what` is absent.
#define FORESIGHT_REQUIRE_DATA(path, what)               \
  if (::foresight::test::data_present((path), (what))) { \
  } else                                                 \
    GTEST_SKIP() << (what) << " is absent (outside CI a skip; in CI a failure)"

/// Mean tracked floor position of the e-puck at `t_s` (nearest valid frame) over the sample's
/// healthy repeats (data/sample/repeats/healthy_*.tracking.csv); `runs` counts them.
std::array<double, 2> healthy_repeats_mean_at(double t_s, int& runs);

/// A run the model itself makes: one rollout of `scene` from (0, 0, 30 deg) for `healthy_s`
/// seconds, then one with the left wheel at 0.85 for `faulty_s` from where it ended (streams
/// `stream` and `stream` + 1 of seed 1234), one frame per 10 ms step; source "simulated".
RobotTrack simulated_track(const Scene& scene, double healthy_s, double faulty_s,
                           std::uint64_t stream);

/// A healthy run the model itself makes, as a tracking system would see it: one rollout of
/// `scene` (its process noise drawn for stream `stream` of seed 99) from `start` for `seconds`,
/// one frame per 10 ms step, each frame's position and heading given white normal jitter of
/// `jitter_m` and `jitter_rad` (from stream `stream` of seed 98); source `source`.
RobotTrack model_run(const Scene& scene, const Pose2& start, double seconds, std::uint64_t stream,
                     double jitter_m, double jitter_rad, const std::string& source = "model");

/// The shipped scene, its `minimal` fidelity drawing process noise `noise`.
Scene minimal_scene_with(const ProcessNoise& noise);

/// `request` predicted on one thread and on two (its `threads` set to each).
std::array<Prediction, 2> predict_on_one_and_two_threads(const Simulator& simulator,
                                                         PredictionRequest request);

/// Checks that `a` and `b` have the same endpoints, bit for bit (`what` names the case).
void expect_same_endpoint_bits(const Prediction& a, const Prediction& b, const std::string& what);

/// The bits of `v`, for tests that compare doubles bit for bit.
inline std::uint64_t double_bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

/// Whether poses `a` and `b` are the same, bit for bit.
inline bool same_bits(const Pose2& a, const Pose2& b) {
  return double_bits(a.x_m) == double_bits(b.x_m) && double_bits(a.y_m) == double_bits(b.y_m) &&
         double_bits(a.theta_rad) == double_bits(b.theta_rad);
}

/// The distance (m) between the centres of poses `a` and `b`.
inline double apart_m(const Pose2& a, const Pose2& b) {
  return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m);
}

/// The swarm of robots starting at `poses` (robot j at poses[j]), none replayed.
inline SwarmStart swarm_of(const std::vector<Pose2>& poses) {
  SwarmStart s;
  for (const Pose2& p : poses) s.robots.push_back(StartPose{p});
  return s;
}

/// The smallest distance (m) between any two robots at any row of `traces` (one a robot).
inline double closest_approach_m(const std::vector<std::vector<TraceRow>>& traces) {
  double closest = INFINITY;
  for (std::size_t k = 0; k < traces[0].size(); ++k)
    for (std::size_t i = 0; i < traces.size(); ++i)
      for (std::size_t j = i + 1; j < traces.size(); ++j)
        closest = std::min(closest, apart_m(traces[i][k].pose, traces[j][k].pose));
  return closest;
}

/// Distance along a ray from (px, py), direction (ux, uy) (unit length), to the circle of
/// radius `radius` about the origin, for a start inside the circle (0 on or outside it):
/// t = -b + sqrt(b^2 - c), b = p.u, c = |p|^2 - radius^2. The reference the simulators' wall
/// distances are tested against.
inline double ray_circle_distance(double px, double py, double ux, double uy, double radius) {
  const double c = px * px + py * py - radius * radius;
  if (c >= 0.0) return 0.0;
  const double b = px * ux + py * uy;
  return -b + std::sqrt(b * b - c);
}

/// Runs `read` and checks it throws InputError whose message is one line, starts with
/// `file:line: ` and contains `what`.
template <typename F>
void expect_input_error(F read, const std::string& file, long line, const std::string& what) {
  try {
    read();
    ADD_FAILURE() << "no InputError for " << file;
  } catch (const InputError& e) {
    const std::string message = e.what();
    const std::string prefix = file + ":" + std::to_string(line) + ": ";
    EXPECT_EQ(message.rfind(prefix, 0), 0u) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

/// Runs `read` and checks it throws InputError whose message is exactly `message` (for the
/// messages that name a file but no line, such as "<file>: file is empty").
template <typename F>
void expect_input_error_message(F read, const std::string& message) {
  try {
    read();
    ADD_FAILURE() << "no InputError, expected: " << message;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

/// A broken input and the one-line refusal it must get: the parameter of the readers'
/// table-driven tests. `name` names the case; `input` is what the test writes or edits (each
/// table says how; `replacement`, when set, is what replaces `input` in a good file); `line`
/// and `fragment` are what expect_input_error checks.
struct BrokenInput {
  const char* name;
  const char* input;
  long line;
  const char* fragment;
  const char* replacement = nullptr;
};

/// The case's name, for INSTANTIATE_TEST_SUITE_P.
inline std::string broken_input_name(const ::testing::TestParamInfo<BrokenInput>& info) {
  return info.param.name;
}

/// The message of the InputError `f` throws, or "" when it throws none (a test then fails on
/// the fragment it looks for in the message).
std::string error_of(const std::function<void()>& f);

/// A controller that ignores its readings and always commands `c`.
class ConstantController final : public StatelessController {
 public:
  explicit ConstantController(WheelCommand c) : c_(c) {}
  WheelCommand step(const ProximityReadings&) const override { return c_; }
  std::string name() const override { return "constant"; }

 private:
  WheelCommand c_;
};

/// A fresh empty directory, removed when the object dies.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  /// Writes `content` to file(name) and returns its path.
  std::string write(const std::string& name, const std::string& content) const;

 private:
  std::string path_;
};

/// The refusals every CSV reader shares, each file written as `name` into `dir` and read by
/// `read(path)`: an empty file ("PATH: file is empty"), the bytes `binary` (line 1, "binary") and
/// a file of `wrong_header` (line 1, `header_fragment`).
template <typename Read>
void expect_empty_binary_and_wrong_header_refused(const ScratchDir& dir, const std::string& name,
                                                  Read read, const std::string& binary,
                                                  const std::string& wrong_header,
                                                  const std::string& header_fragment) {
  const std::string p = dir.file(name);
  dir.write(name, "");
  expect_input_error_message([&] { read(p); }, p + ": file is empty");
  dir.write(name, binary);
  expect_input_error([&] { read(p); }, p, 1, "binary");
  dir.write(name, wrong_header);
  expect_input_error([&] { read(p); }, p, 1, header_fragment);
}

struct CommandResult {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};
/// Runs the built foresight command with `args` (a shell-quoted argument string).
CommandResult run_foresight(const std::string& args);

/// Runs the built foresight command with `args`, its standard input a pipe from the shell
/// command `producer` (in which `FORESIGHT` stands for the command itself).
CommandResult run_foresight_fed(const std::string& producer, const std::string& args);

/// `s` in single quotes, for a path in run_foresight's argument string.
inline std::string quoted(const std::string& s) { return "'" + s + "'"; }

/// Checks a refused run: exit 2, nothing on stdout, one line on stderr (ending in its line
/// break) containing `names`.
void expect_refused(const CommandResult& r, const std::string& names);

/// A command line that must be refused, and a fragment of the one-line reason (the parameter
/// of the CLI tests' bad-input suites).
struct BadCase {
  const char* args;
  const char* fragment;
};

/// Runs `args`, each "DIR" in it replaced by dir.path(), with `--out DIR/out.csv`, and checks
/// cli.md's contract for bad input: exit 2, one line on stderr containing `fragment`, nothing
/// on stdout and no output file.
void expect_bad_input_refused(const ScratchDir& dir, std::string args, const std::string& fragment);

/// The CSV file at `path` with `edit` applied to the fields of every row after the header (a
/// naive split on commas: for the shipped logs and sweeps, which quote nothing).
std::string edited_csv(const std::string& path,
                       const std::function<void(std::vector<std::string>&)>& edit);

/// The pieces of `text` between the separators `sep`, with an empty last piece when `text` ends
/// in one (a CSV row "a,b," has three cells).
std::vector<std::string> split_fields(const std::string& text, char sep = ',');

/// The lines of `text` (no empty last line for its final line break).
std::vector<std::string> lines_of(const std::string& text);

/// Every path under `dir`, one a line, in the order the directory walk gives them.
std::string tree_listing(const std::string& dir);

/// Reads a whole file into a string ("" if it cannot be read).
std::string read_file(const std::string& path);

}  // namespace foresight::test
