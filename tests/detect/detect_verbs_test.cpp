// The detect, repeats, roc and figures verbs: their output on the shipped sample, determinism
// across --threads, and bad input giving exit 2, one line naming the file (and line) and no
// output files.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_support.hpp"

namespace foresight {
namespace {

using test::expect_refused;
using test::lines_of;
using test::quoted;

const std::string kSample = "data/sample/long/fault_at_60s_a.tracking.csv";

/// The first `rows` data rows of the sample (after its 7 header lines), one line break each.
std::string sample_head(std::size_t rows, std::vector<std::string>* out_lines = nullptr) {
  const std::vector<std::string> lines = lines_of(test::read_file(test::repo_path(kSample)));
  std::string text;
  for (std::size_t i = 0; i < 7 + rows && i < lines.size(); ++i) {
    text += lines[i] + "\n";
    if (out_lines) out_lines->push_back(lines[i]);
  }
  return text;
}

std::string join(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

TEST(DetectVerb, DetectsTheFaultOfTheShippedSample) {
  const auto r = test::run_foresight("detect --tracking " + quoted(test::repo_path(kSample)) +
                                     " --body epuck --period 10 --samples 20 --onset 60 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["windows"].size(), 12u);
  for (const char* key : {"t0_s", "t1_s", "start", "predicted_mean_m", "predicted_cov_m2",
                          "observed_m", "distance_m", "smoothed_m", "mahalanobis", "p_value",
                          "surprise", "log_score", "energy_score_m", "score", "fault"})
    EXPECT_TRUE(j["windows"][0].contains(key)) << key;
  EXPECT_EQ(j["windows"][3]["t0_s"], 30.0);
  EXPECT_EQ(j["windows_skipped"], 0);
  // The default: the surprise, its threshold from one false alarm an hour at 10 s windows.
  EXPECT_EQ(j["score_name"], "surprise");
  EXPECT_NEAR(j["threshold"].get<double>(), -std::log10(10.0 / 3600.0), 1e-12);
  for (const auto& w : j["windows"]) {
    EXPECT_GT(w["p_value"].get<double>(), 0.0);
    EXPECT_LE(w["p_value"].get<double>(), 1.0);
  }
  EXPECT_EQ(j["fidelity"], "minimal");
  // Healthy until 60 s: no alarm before it, an alarm after it.
  ASSERT_TRUE(j["first_alarm_s"].is_number());
  EXPECT_GT(j["first_alarm_s"].get<double>(), 60.0);
  EXPECT_EQ(j["false_alarms_before_onset"], 0);
  EXPECT_DOUBLE_EQ(j["latency_s"].get<double>(), j["first_alarm_s"].get<double>() - 60.0);
}

TEST(DetectVerb, PrintsWhenTheFaultWasDetected) {
  const auto r = test::run_foresight("detect --tracking " + quoted(test::repo_path(kSample)) +
                                     " --samples 10 --onset 60");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("fault detected at t = "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("after the fault onset at 60.0 s"), std::string::npos) << r.out;
  EXPECT_EQ(r.err, "") << "no progress lines when stderr is not a terminal";
}

TEST(DetectVerb, ReportsProgressWhenStderrIsATerminal) {
  int master = -1, slave = -1;
  ASSERT_EQ(::openpty(&master, &slave, nullptr, nullptr, nullptr), 0);
  const std::string sample = test::repo_path(kSample);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::dup2(slave, STDERR_FILENO);
    const int null_out = ::open("/dev/null", O_WRONLY);
    ::dup2(null_out, STDOUT_FILENO);
    ::close(master);
    ::execl(FORESIGHT_CLI_PATH, FORESIGHT_CLI_PATH, "detect", "--tracking", sample.c_str(),
            "--samples", "5", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(slave);
  std::string terminal;
  char buffer[4096];
  for (ssize_t n; (n = ::read(master, buffer, sizeof buffer)) > 0;) terminal.append(buffer, n);
  int status = 0;
  ::waitpid(child, &status, 0);
  ::close(master);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << terminal;
  EXPECT_NE(terminal.find("\rdetect: window 0, t = 10.0 s"), std::string::npos) << terminal;
  EXPECT_NE(terminal.find("% of the file read"), std::string::npos) << terminal;
  EXPECT_EQ(terminal.back(), '\r') << "the progress line is cleared at the end";
}

TEST(DetectVerb, GivesTheSameWindowsForAnyThreadCount) {
  const std::string args =
      "detect --tracking " + quoted(test::repo_path(kSample)) + " --samples 7 --seed 9 --json";
  const auto one = test::run_foresight(args + " --threads 1");
  const auto two = test::run_foresight(args + " --threads 2");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(nlohmann::json::parse(one.out)["windows"].dump(),
            nlohmann::json::parse(two.out)["windows"].dump());
}

TEST(DetectVerb, WritesItsWindowsCsv) {
  test::ScratchDir dir;
  const std::string out = dir.file("windows.csv");
  const auto r = test::run_foresight("detect --tracking " + quoted(test::repo_path(kSample)) +
                                     " --samples 4 --period 30 --out " + quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> rows = lines_of(test::read_file(out));
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0].rfind("index,t0_s,t1_s,skipped,", 0), 0u) << rows[0];
  EXPECT_EQ(rows[4].rfind("3,90,120,0,", 0), 0u) << rows[4];
}

TEST(DetectVerb, RefusesBadInputAndWritesNothing) {
  test::ScratchDir dir;
  std::vector<std::string> rows;
  sample_head(120, &rows);  // 7 header lines, data rows on lines 8..127
  const auto with_row = [&](std::size_t line, const std::string& row) {
    std::vector<std::string> copy = rows;
    copy[line - 1] = row;
    return join(copy);
  };
  std::vector<std::string> fields;
  {
    std::istringstream s(rows[49]);  // line 50
    for (std::string f; std::getline(s, f, ',');) fields.push_back(f);
  }
  const auto row_with = [&](std::size_t field, const std::string& value) {
    std::vector<std::string> f = fields;
    f[field] = value;
    std::string r;
    for (std::size_t i = 0; i < f.size(); ++i) r += (i ? "," : "") + f[i];
    return r;
  };
  const std::string full = join(rows);
  struct Case {
    std::string name, content, names;
  };
  const std::vector<Case> cases{
      {"empty.csv", "", "empty.csv: "},
      {"binary.csv",
       std::string("\x7f"
                   "ELF\0\1\2\3\0\0",
                   10),
       "binary.csv"},
      {"truncated.csv", full + fields[0] + "," + fields[1] + ",0.0000", "truncated.csv:128:"},
      {"short.csv", with_row(50, fields[0] + "," + fields[1] + ",0.1,0.2"), "short.csv:50:"},
      {"nan.csv", with_row(50, row_with(14, "nan")), "nan.csv:50:"},
      {"backwards.csv", with_row(50, row_with(1, "0.100000")), "backwards.csv:50:"},
  };
  const std::string out = dir.file("out.csv"), figures = dir.file("figures");
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const std::string path = dir.write(c.name, c.content);
    SCOPED_TRACE(c.name);
    // --figures costs a Python start-up: checked on the first and last case only.
    const bool draw = i == 0 || i + 1 == cases.size();
    expect_refused(
        test::run_foresight("detect --tracking " + quoted(path) + " --period 0.5 --out " +
                            quoted(out) + (draw ? " --figures " + quoted(figures) : std::string())),
        c.names);
    EXPECT_FALSE(std::filesystem::exists(out));
    EXPECT_FALSE(std::filesystem::exists(figures));
  }
  const std::string good = dir.write("good.csv", full);
  expect_refused(test::run_foresight("detect --tracking " + quoted(good) +
                                     " --body robot --period 0.5 --out " + quoted(out)),
                 "good.csv:4: no rigid body named 'robot' (bodies: arena, epuck)");
  expect_refused(
      test::run_foresight("detect --tracking " + quoted(good) + " --period 0 --out " + quoted(out)),
      "--period");
  expect_refused(
      test::run_foresight("detect --tracking " + quoted(good) + " --period 5 --out " + quoted(out)),
      "good.csv: the run");  // 1 s of data: shorter than one period
  expect_refused(test::run_foresight("detect --tracking " + quoted(dir.file("missing.csv"))),
                 "missing.csv");
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(DetectVerb, RefusesABadFalseAlarmRateOrStartSigma) {
  test::ScratchDir dir;
  const std::string run = " --tracking " + quoted(test::repo_path(kSample));
  const std::string pose = " --pose 0.2,-0.2,45 --healthy " +
                           quoted(test::repo_path("data/sample/repeats/healthy_00.tracking.csv")) +
                           " --faulty " +
                           quoted(test::repo_path("data/sample/repeats/healthy_01.tracking.csv"));
  for (const char* rate : {"0", "-2", "nan", "inf", "lots"})
    test::expect_bad_input_refused(dir, "detect" + run + " --false-alarm-rate " + rate,
                                   "--false-alarm-rate");
  test::expect_bad_input_refused(dir, "detect" + run + " --false-alarm-rate 1 --threshold 3",
                                 "--false-alarm-rate");
  test::expect_bad_input_refused(dir, "detect" + run + " --false-alarm-rate 2000",
                                 "--false-alarm-rate");
  test::expect_bad_input_refused(dir, "repeats" + pose + " --start-sigma -0.001,2",
                                 "--start-sigma");
  test::expect_bad_input_refused(dir, "repeats" + pose + " --start-sigma 0.001,nan",
                                 "--start-sigma");
}

TEST(DetectVerb, RefusesARunWithNoWindowItCouldEvaluate) {
  test::ScratchDir dir;
  // The sample's frames moved 2 m away, outside the arena: every window's start is refused.
  std::vector<std::string> rows;
  sample_head(7000, &rows);
  std::vector<std::string> moved(rows.begin(), rows.begin() + 7);
  for (std::size_t i = 7; i < rows.size(); ++i) {
    std::vector<std::string> f;
    for (std::size_t from = 0;;) {  // every field, empty trailing ones included
      const std::size_t comma = rows[i].find(',', from);
      f.push_back(rows[i].substr(from, comma - from));
      if (comma == std::string::npos) break;
      from = comma + 1;
    }
    std::string row;
    for (std::size_t k = 0; k < f.size(); ++k) {
      std::string v = f[k];
      // The e-puck's floor position columns (X, Z with Y up), moved by 2 m.
      if ((k == 14 || k == 16) && !v.empty()) v = std::to_string(std::stod(v) + 2.0);
      row += (k ? "," : "") + v;
    }
    moved.push_back(row);
  }
  const std::string path = dir.write("outside.csv", join(moved));
  const auto r = test::run_foresight("detect --tracking " + quoted(path) + " --period 10 --out " +
                                     quoted(dir.file("out.csv")));
  expect_refused(r, "outside.csv: no window could be evaluated");
  EXPECT_EQ(r.out.find("no fault detected"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.file("out.csv")));
}

TEST(RocVerb, GivesCurvesPerPeriodOnTheSample) {
  test::ScratchDir dir;
  const std::string manifest =
      dir.write("runs.csv", "file,fault_onset_s\n" + test::repo_path(kSample) + ",60\n");
  const std::string out = dir.file("roc.csv");
  const auto r = test::run_foresight("roc --runs " + quoted(manifest) +
                                     " --period 10 15 --samples 4 --json --out " + quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["curves"].size(), 2u);
  const nlohmann::json& c = j["curves"][0];
  EXPECT_EQ(c["period_s"], 10.0);
  EXPECT_EQ(c["negatives"], 6);  // windows ending by 60 s
  EXPECT_EQ(c["positives"], 6);
  EXPECT_GE(c["auc"].get<double>(), 0.0);
  EXPECT_LE(c["auc"].get<double>(), 1.0);
  EXPECT_TRUE(c["points"][0]["threshold_m"].is_null());  // +infinity
  EXPECT_EQ(c["points"][0]["tpr"], 0.0);
  EXPECT_EQ(c["points"].back()["fpr"], 1.0);
  for (const char* s : {"distance", "smoothed", "mahalanobis"}) {
    EXPECT_TRUE(c["scores"].contains(s)) << s;
    EXPECT_TRUE(c["scores"][s]["at_zero_fpr"]["false_alarms_per_hour"].is_number());
  }
  EXPECT_EQ(c["scores"]["distance"]["auc"], c["auc"]);
  EXPECT_EQ(j["curves"][1]["positives"], 4);  // 60-75 .. 105-120 s
  const std::vector<std::string> rows = lines_of(test::read_file(out));
  ASSERT_GT(rows.size(), 6u);
  EXPECT_EQ(rows[0], "period_s,score,thresholds,fpr,tpr");
  EXPECT_EQ(rows[1].rfind("10,distance,inf,0,0", 0), 0u) << rows[1];
}

TEST(RocVerb, RefusesABadManifest) {
  test::ScratchDir dir;
  const std::string manifest = dir.write("runs.csv", "file,fault_onset_s\nmissing.csv,60\n");
  expect_refused(test::run_foresight("roc --runs " + quoted(manifest) + " --samples 4"),
                 "missing.csv");
  const std::string nan = dir.write("nan.csv", "file,fault_onset_s\na.csv,NaN\n");
  expect_refused(test::run_foresight("roc --runs " + quoted(nan)), "nan.csv:2:");
}

TEST(RepeatsVerb, GivesRatesOverTime) {
  std::string healthy, faulty;
  for (int i = 0; i < 5; ++i) {
    const std::string f = quoted(
        test::repo_path("data/sample/repeats/healthy_0" + std::to_string(i) + ".tracking.csv"));
    (i < 3 ? healthy : faulty) += " " + f;
  }
  // The sample ships healthy repeats only: two of them stand in for "faulty" runs here.
  const auto r = test::run_foresight("repeats --healthy" + healthy + " --faulty" + faulty +
                                     " --pose 0.2,-0.2,45 --horizon 20 --samples 10 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["times_s"].size(), 41u);
  ASSERT_EQ(j["tpr"].size(), 41u);
  ASSERT_EQ(j["fpr"].size(), 41u);
  EXPECT_EQ(j["threshold"], 0.02);  // the documented default
  EXPECT_EQ(j["runs"].size(), 5u);
  // Healthy runs against the healthy prediction: no flags with the default threshold.
  for (const auto& v : j["fpr"]) EXPECT_EQ(v.get<double>(), 0.0);
  for (const auto& v : j["tpr"]) EXPECT_EQ(v.get<double>(), 0.0);
  EXPECT_LT(j["healthy_max"]["distance_m"].get<double>(), 0.02);
}

bool matplotlib_available() {
  return std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0 ||
         std::system("python3 -c 'import matplotlib' >/dev/null 2>&1") == 0;
}

TEST(FiguresVerb, DrawsPngAndSvgAndRedrawsFromItsData) {
  if (!matplotlib_available()) GTEST_SKIP() << "python3-matplotlib is not installed";
  test::ScratchDir dir;
  const std::string figures = dir.file("figures");
  const auto r = test::run_foresight("detect --tracking " + quoted(test::repo_path(kSample)) +
                                     " --samples 4 --period 30 --onset 60 --figures " +
                                     quoted(figures) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["figures"].size(), 9u);  // four figures as PNG and SVG, and their data
  for (const char* name :
       {"detect_trajectory", "detect_windows", "detect_scores", "detect_reliability"}) {
    for (const char* ext : {".png", ".svg"}) {
      const std::string f = figures + "/" + name + ext;
      EXPECT_GT(std::filesystem::file_size(f), 1000u) << f;
    }
  }
  EXPECT_EQ(test::read_file(figures + "/detect_trajectory.png").substr(1, 3), "PNG");
  EXPECT_NE(test::read_file(figures + "/detect_scores.svg").find("<svg"), std::string::npos);

  const std::string again = dir.file("again");
  const auto redraw = test::run_foresight(
      "figures --data " + quoted(figures + "/detect_data.json") + " --out " + quoted(again));
  ASSERT_EQ(redraw.exit_code, 0) << redraw.err;
  EXPECT_TRUE(std::filesystem::exists(again + "/detect_windows.svg"));
  expect_refused(test::run_foresight("figures --data " + quoted(figures + "/detect_scores.svg") +
                                     " --out " + quoted(again)),
                 "detect_scores.svg: not a JSON object");
}

TEST(FiguresVerb, RefusesClearlyWithoutMatplotlib) {
  test::ScratchDir dir;
  const std::string figures = dir.file("figures");
  ::setenv("FORESIGHT_PYTHON", "/nonexistent/python3", 1);
  const auto r = test::run_foresight("detect --tracking " + quoted(test::repo_path(kSample)) +
                                     " --samples 4 --figures " + quoted(figures));
  ::unsetenv("FORESIGHT_PYTHON");
  expect_refused(r, "python3-matplotlib");
  EXPECT_FALSE(std::filesystem::exists(figures));
}

}  // namespace
}  // namespace foresight
