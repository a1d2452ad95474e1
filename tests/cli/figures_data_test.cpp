// `foresight figures` on hostile data files: bounded size and nesting, the shape each figure
// kind needs, one line on stderr, exit status 2 and nothing left behind. The drawing itself is
// replaced by a stand-in python (FORESIGHT_PYTHON) so that the checks run in no time.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "support/test_support.hpp"

namespace foresight {
namespace {
namespace figures_data_test {

using nlohmann::json;
using test::quoted;

/// A stand-in for python3 with matplotlib: `-c ...` succeeds, and "drawing" KIND writes
/// OUT/KIND_stand_in.png. While it lives, FORESIGHT_PYTHON points at it.
class StandInPython {
 public:
  StandInPython() {
    const std::string path = dir_.write("python3",
                                        "#!/bin/sh\n"
                                        "if [ \"$1\" = \"-c\" ]; then exit 0; fi\n"
                                        ": >\"$4/$2_stand_in.png\"\n");
    std::filesystem::permissions(path, std::filesystem::perms::owner_all);
    ::setenv("FORESIGHT_PYTHON", path.c_str(), 1);
  }
  ~StandInPython() { ::unsetenv("FORESIGHT_PYTHON"); }
  StandInPython(const StandInPython&) = delete;
  StandInPython& operator=(const StandInPython&) = delete;

 private:
  test::ScratchDir dir_;
};

/// The smallest detect data the figures can be drawn from: one window of two rollouts.
json detect_data() {
  const json window = {{"index", 0},
                       {"t0_s", 0.0},
                       {"t1_s", 10.0},
                       {"skipped", false},
                       {"seed", 1},
                       {"fault", false},
                       {"start", {0.0, 0.0, 0.5}},
                       {"predicted_mean_m", {0.1, 0.0}},
                       {"predicted_median_m", {0.1, 0.0}},
                       {"predicted_cov_m2", {{1e-4, 0.0}, {0.0, 1e-4}}},
                       {"observed_m", {0.1, 0.01}},
                       {"distance_m", 0.01},
                       {"smoothed_m", 0.01},
                       {"mahalanobis", 1.0},
                       {"p_value", 0.5},
                       {"surprise", 0.3},
                       {"endpoints_m", {{0.1, 0.0}, {0.11, 0.0}}},
                       {"predicted_path_m", {{0.0, 0.0}, {0.1, 0.0}}},
                       {"rollout_paths_m", {{{0.0, 0.0}, {0.1, 0.0}}}}};
  return {{"figure_kind", "detect"},
          {"tracking", "run.csv"},
          {"fidelity", "minimal"},
          {"period_s", 10.0},
          {"samples", 2},
          {"smooth_windows", 3},
          {"score_name", "surprise"},
          {"threshold", 3.0},
          {"position_noise_m", 0.00025},
          {"onset_s", nullptr},
          {"first_alarm_s", nullptr},
          {"observed_path", {{0.0, 0.0, 0.0}, {10.0, 0.1, 0.01}}},
          {"windows", {window}},
          {"figure",
           {{"arena_radius_m", 0.4}, {"circle_threshold_m", 0.07}, {"ellipse_threshold", 3.0}}}};
}

/// Runs `figures --data FILE --out DIR/out`; checks the refusal names `file` and `fragment`
/// and leaves no output directory (nor its temporary folder).
void expect_figures_refuse(const test::ScratchDir& dir, const std::string& file,
                           const std::string& fragment) {
  const std::string out = dir.file("out");
  const auto r = test::run_foresight("figures --data " + quoted(file) + " --out " + quoted(out));
  test::expect_refused(r, file + ": ");
  EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out)) << "left " << out;
}

void expect_data_refused(const json& data, const std::string& fragment) {
  test::ScratchDir dir;
  expect_figures_refuse(dir, dir.write("detect_data.json", data.dump()), fragment);
}

TEST(FiguresData, DrawsTheSmallestDetectData) {
  StandInPython python;
  test::ScratchDir dir;
  const std::string data = dir.write("detect_data.json", detect_data().dump());
  const auto r =
      test::run_foresight("figures --data " + quoted(data) + " --out " + quoted(dir.file("out")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir.file("out/detect_stand_in.png")));
}

TEST(FiguresData, RefusesDeepNestingWithoutCrashing) {
  // 100 000 nested arrays crashed the command (SIGSEGV) and left its temporary folder.
  StandInPython python;
  std::string deep = "{\"figure_kind\": \"detect\", \"x\": ";
  deep += std::string(100000, '[') + std::string(100000, ']') + "}";
  test::ScratchDir dir;
  expect_figures_refuse(dir, dir.write("deep.json", deep), "JSON nested deeper than 32 levels");
  // Just inside the bound, the nesting itself is fine (the shape is what is then wrong).
  std::string inside = "{\"figure_kind\": \"detect\", \"windows\": ";
  inside += std::string(31, '[') + std::string(31, ']') + "}";
  test::ScratchDir dir2;
  expect_figures_refuse(dir2, dir2.write("inside.json", inside), "'figure' is missing");
}

TEST(FiguresData, RefusesTooManyWindows) {
  // 1700 windows (1.4 MB) took 3.5 min and 700 MB, then a traceback: matplotlib cannot draw
  // that many panels.
  StandInPython python;
  json d = detect_data();
  const json w = d["windows"][0];
  for (int i = 0; i < 1700; ++i) d["windows"].push_back(w);
  expect_data_refused(d, "'windows' must hold 1 to 500 elements, not 1701");
  d["windows"] = json::array();
  expect_data_refused(d, "'windows' must hold 1 to 500 elements, not 0");  // a division by zero
}

TEST(FiguresData, RefusesAMissingKeyOrAWrongTypeNamingIt) {
  StandInPython python;
  json d = detect_data();
  d["windows"][0].erase("predicted_cov_m2");
  expect_data_refused(d, "'windows[0].predicted_cov_m2' is missing");
  d = detect_data();
  d["windows"][0]["t1_s"] = "10";
  expect_data_refused(d, "'windows[0].t1_s' must be a number, not a string");
  d = detect_data();
  d["score_name"] = "bogus";
  expect_data_refused(d, "'score_name' must be distance, smoothed, mahalanobis or surprise");
  d = detect_data();
  d["observed_path"][1] = {10.0, 0.1};
  expect_data_refused(d, "'observed_path[1]' must hold 3 elements, not 2");
}

TEST(FiguresData, RefusesNumbersTheFiguresCannotDraw) {
  StandInPython python;
  json d = detect_data();
  d["windows"][0]["predicted_cov_m2"][1][1] = -1e-4;  // a math domain error in Python
  expect_data_refused(d, "'windows[0].predicted_cov_m2[1][1]' must be a finite number in [0, ");
  d = detect_data();
  d["windows"][0]["observed_m"][0] = 1e300;  // x ** 2 overflows in Python
  expect_data_refused(d, "'windows[0].observed_m[0]' must be a finite number in [-10000, 10000]");
  d = detect_data();
  d["windows"][0]["p_value"] = 2.0;
  expect_data_refused(d, "'windows[0].p_value' must be a finite number in [0, 1]");
  // A number too large for a double, as digits or with an exponent.
  for (const std::string& huge : {std::string("1e400"), "1" + std::string(400, '0')}) {
    std::string text = detect_data().dump();
    text.replace(text.find("\"period_s\":10.0"), 15, "\"period_s\":" + huge);
    test::ScratchDir dir;
    expect_figures_refuse(dir, dir.write("detect_data.json", text), "number overflow");
  }
}

TEST(FiguresData, RefusesHugeArraysAndTexts) {
  StandInPython python;
  json d = detect_data();
  json cloud = json::array();
  for (int i = 0; i <= 100000; ++i) cloud.push_back({0.0, 0.0});
  d["windows"][0]["endpoints_m"] = cloud;
  expect_data_refused(d, "'windows[0].endpoints_m' must hold 0 to 100000 elements, not 100001");
  d = detect_data();
  d["tracking"] = std::string(5000, 'x');
  expect_data_refused(d, "'tracking' is longer than 4096 bytes");
}

TEST(FiguresData, RefusesAFileTooLargeAndBadJsonNamingTheLine) {
  StandInPython python;
  test::ScratchDir dir;
  const std::string big =
      dir.write("big.json", "{\"figure_kind\": \"detect\", \"pad\": \"" +
                                std::string(std::size_t{33} << 20, 'x') + "\"}");
  expect_figures_refuse(dir, big, "file is larger than 32 MiB");
  test::ScratchDir dir2;
  expect_figures_refuse(dir2, dir2.write("cut.json", "{\"figure_kind\":\n\"detect\",\n\"x\": [1,"),
                        "line 3: ");
  test::ScratchDir dir3;
  expect_figures_refuse(dir3, dir3.write("kind.json", "{\"figure_kind\": \"pie\"}"),
                        "unknown figure_kind 'pie'");
  // A FIFO blocked the command for ever; a device never ended.
  test::ScratchDir dir4;
  const std::string fifo = dir4.file("fifo.json");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expect_figures_refuse(dir4, fifo, "not a regular file");
  expect_figures_refuse(dir4, "/dev/zero", "not a regular file");
}

TEST(FiguresData, AcceptsWhatDetectRepeatsAndRocWriteAndRefusesTheirDataDamaged) {
  StandInPython python;
  test::ScratchDir dir;
  const std::string run = quoted(test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv"));
  const std::string healthy = test::repo_path("data/sample/repeats/healthy_0");
  const std::string manifest =
      dir.write("runs.csv", "file,fault_onset_s\n" +
                                test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv") +
                                ",60\n" + healthy + "0.tracking.csv,\n");
  const std::string commands[] = {
      "detect --tracking " + run + " --samples 4 --period 30 --onset 60 --figures " +
          quoted(dir.file("detect")),
      "repeats --healthy " + quoted(healthy + "0.tracking.csv") + " " +
          quoted(healthy + "1.tracking.csv") + " --faulty " + quoted(healthy + "2.tracking.csv") +
          " --pose 0.2,-0.2,45 --horizon 20 --samples 10 --figures " + quoted(dir.file("repeats")),
      "roc --runs " + quoted(manifest) + " --period 10 20 --samples 4 --figures " +
          quoted(dir.file("roc"))};
  for (const std::string& c : commands) {
    const auto r = test::run_foresight(c);
    ASSERT_EQ(r.exit_code, 0) << c << "\n" << r.err;
  }
  for (const char* kind : {"detect", "repeats", "roc"}) {
    const std::string data = dir.file(std::string(kind) + "/" + kind + "_data.json");
    const auto r = test::run_foresight("figures --data " + quoted(data) + " --out " +
                                       quoted(dir.file(std::string("again_") + kind)));
    EXPECT_EQ(r.exit_code, 0) << kind << ": " << r.err;
  }
  const auto damaged = [&](const char* kind, const std::function<void(json&)>& edit,
                           const std::string& fragment) {
    json d = json::parse(test::read_file(dir.file(std::string(kind) + "/" + kind + "_data.json")));
    edit(d);
    test::ScratchDir scratch;
    expect_figures_refuse(scratch, scratch.write(std::string(kind) + "_data.json", d.dump()),
                          fragment);
  };
  damaged(
      "repeats", [](json& d) { d["figure_times_index"][0] = 999; },
      "'figure_times_index[0]' must be an index below 41");
  damaged(
      "repeats", [](json& d) { d["runs"][1]["p_value"].erase(0); },
      "'runs[1].p_value' must hold 41 elements, not 40");
  damaged(
      "roc", [](json& d) { d["curves"] = json::array(); },
      "'curves' must hold 1 to 16 elements, not 0");
  damaged(
      "roc", [](json& d) { d["curves"][0]["scores"]["smoothed"]["points"][0]["fpr"] = 2; },
      "'curves[0].scores.smoothed.points[0].fpr' must be a finite number in [0, 1]");
  damaged(
      "roc", [](json& d) { d["curves"][1]["runs"][0]["windows"][2].erase("skipped"); },
      "'curves[1].runs[0].windows[2].skipped' is missing");
}

bool matplotlib_importable() {
  return std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0;
}

TEST(FiguresData, ThePlottingScriptGivesOneLineNotATraceback) {
  if (!matplotlib_importable()) GTEST_SKIP() << "python3-matplotlib is not installed";
  test::ScratchDir dir;
  const std::string script = test::repo_path("scripts/plot_figures.py");
  const std::string cases[][2] = {
      {"{\"figure_kind\": \"detect\"}", "missing key 'figure'"},
      {"{\"x\": " + std::string(100000, '[') + std::string(100000, ']') + "}", "RecursionError"}};
  int k = 0;
  for (const auto& [text, fragment] : cases) {
    const std::string data = dir.write("data" + std::to_string(k++) + ".json", text);
    const std::string err = dir.file("err");
    const int status = std::system(("/usr/bin/python3 " + quoted(script) + " detect " +
                                    quoted(data) + " " + quoted(dir.path()) + " 2>" + quoted(err))
                                       .c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << fragment;
    const std::string message = test::read_file(err);
    EXPECT_EQ(message.rfind("plot_figures: " + data + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(fragment), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), message.size() - 1) << message;
  }
}

}  // namespace figures_data_test
}  // namespace
}  // namespace foresight
