// Faults with onsets on the command line, and synthetic labelled runs: `simulate
// --tracking-out --onboard-out` writes what `track`, `detect` and `calibrate motion` read, and
// `detect` finds a fault the run was given after its onset, and none in a healthy run.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/test_support.hpp"

namespace foresight {
namespace {
namespace synthetic_run_cli {

using test::run_foresight;

std::string quoted(const std::string& s) { return "'" + s + "'"; }

/// Two synthetic 120 s runs from (0, 0, 30 deg), written once for every test of the file: a
/// healthy one and one whose left wheel slows to 0.85 at t = 60 s (as the recorded
/// fault_at_60s runs), with 0.4 % of the frames dropped (the recorded runs' share).
class SyntheticRuns : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::ScratchDir;
    for (const char* name : {"healthy", "faulty"}) {
      const std::string fault = std::string(name) == "faulty" ? " --fault left=0.85@60" : "";
      const auto r =
          run_foresight("simulate --pose 0,0,30 --duration 120 --dropout 0.004" + fault +
                        " --tracking-out " + quoted(run(name) + ".tracking.csv") +
                        " --onboard-out " + quoted(run(name) + ".onboard.csv") + " --json");
      ASSERT_EQ(r.exit_code, 0) << r.err;
      const auto j = nlohmann::json::parse(r.out);
      EXPECT_EQ(j["tracking"]["frames"], 14401);
      EXPECT_EQ(j["onboard"]["rows"], 12000);
    }
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string run(const std::string& name) { return dir_->file(name); }
  /// What `foresight VERB --tracking <run NAME's tracking> ARGS --json` prints, parsed (null,
  /// and a failure, when it does not exit 0).
  static nlohmann::json json_on(const std::string& verb, const std::string& name,
                                const std::string& args = "") {
    const auto r = run_foresight(verb + " --tracking " + quoted(run(name) + ".tracking.csv") +
                                 args + " --json");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
  }
  static test::ScratchDir* dir_;
};
test::ScratchDir* SyntheticRuns::dir_ = nullptr;

TEST_F(SyntheticRuns, TrackListsTheirBodiesAndConvertsTheRobot) {
  const auto j = json_on("track", "faulty");
  ASSERT_EQ(j["bodies"].size(), 2u);
  EXPECT_EQ(j["bodies"][0]["name"], "arena");
  EXPECT_EQ(j["bodies"][1]["name"], "epuck");
  EXPECT_EQ(j["bodies"][1]["frames"], 14401);
  const int valid = j["bodies"][1]["valid_frames"];
  EXPECT_GT(valid, 14401 - 58 - 40);  // 58 dropped frames expected, sd 7.6
  EXPECT_LT(valid, 14401 - 58 + 40);
  EXPECT_DOUBLE_EQ(j["bodies"][1]["t_end_s"].get<double>(), 120.0);
  const std::string poses = dir_->file("poses.csv");
  const auto c = run_foresight("track --tracking " + quoted(run("faulty") + ".tracking.csv") +
                               " --body epuck --out " + quoted(poses));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_TRUE(std::filesystem::exists(poses));
}

TEST_F(SyntheticRuns, DetectFlagsTheFaultyRunOnlyAfterItsOnset) {
  const auto j = json_on("detect", "faulty", " --onset 60");
  ASSERT_EQ(j["windows"].size(), 12u);
  int flagged_after = 0;
  for (const auto& w : j["windows"]) {
    if (w["t1_s"].get<double>() <= 60.0 + 1e-9)
      EXPECT_FALSE(w["fault"].get<bool>()) << w.dump();
    else if (w["fault"].get<bool>())
      ++flagged_after;
  }
  // A 15 % slower wheel puts the robot centimetres off within 20 s: found in most windows
  // after it (four here, their p-values below 1e-3 where 3e-3 flags).
  EXPECT_GE(flagged_after, 2);
}

TEST_F(SyntheticRuns, DetectRaisesNoAlarmOnTheHealthyRun) {
  const auto j = json_on("detect", "healthy");
  ASSERT_EQ(j["windows"].size(), 12u);
  for (const auto& w : j["windows"]) EXPECT_FALSE(w["fault"].get<bool>()) << w.dump();
}

TEST_F(SyntheticRuns, CalibrateMotionRecoversTheModelTheRunWasMadeWith) {
  const std::string out = dir_->file("cal.yaml");
  const auto r = run_foresight(
      "calibrate motion --tracking " + quoted(run("healthy") + ".tracking.csv") + " --onboard " +
      quoted(run("healthy") + ".onboard.csv") + " --out " + quoted(out) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto p = nlohmann::json::parse(r.out)["parameters"];
  const Scene shipped = load_scene(SceneFiles{});
  const auto& w = shipped.calibration.wheels;
  // The run's wheels differ from the calibration's by its drawn gains (sd 0.17 %).
  EXPECT_NEAR(p["left_wheel_radius_m"].get<double>(), w.left_wheel_radius_m,
              0.01 * w.left_wheel_radius_m);
  EXPECT_NEAR(p["right_wheel_radius_m"].get<double>(), w.right_wheel_radius_m,
              0.01 * w.right_wheel_radius_m);
  EXPECT_NEAR(p["wheel_separation_m"].get<double>(), w.wheel_separation_m,
              0.01 * w.wheel_separation_m);
  EXPECT_NEAR(p["pivot_x_m"].get<double>(), shipped.calibration.tracking.pivot_x_m, 1e-3);
  EXPECT_NEAR(p["pivot_y_m"].get<double>(), shipped.calibration.tracking.pivot_y_m, 1e-3);
  EXPECT_NEAR(p["lag_time_constant_s"].get<double>(), shipped.calibration.motor.lag_time_constant_s,
              0.25 * shipped.calibration.motor.lag_time_constant_s);
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST_F(SyntheticRuns, TheTraceIsTheRecordedRunsRollout) {
  const std::string trace = dir_->file("trace.csv");
  const auto r = run_foresight(
      "simulate --pose 0,0,30 --duration 120 --fault left=0.85@60 "
      "--json --out " +
      quoted(trace));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The on-board log holds the trace's readings and commands, row by row.
  const std::string log = test::read_file(run("faulty") + ".onboard.csv");
  const std::string csv = test::read_file(trace);
  const std::string row_6000 = "60.000,";
  const auto at = log.find("\n" + row_6000);
  ASSERT_NE(at, std::string::npos);
  const std::string logged =
      log.substr(at + 1 + row_6000.size(), log.find('\n', at + 1) - at - 1 - row_6000.size());
  // The trace's row of step 6000 (t = 60.01 s after it) ends with the same readings and commands.
  const auto trace_at = csv.find("\n60.01,");
  ASSERT_NE(trace_at, std::string::npos);
  const std::string trace_row =
      csv.substr(trace_at + 1, csv.find('\n', trace_at + 1) - trace_at - 1);
  EXPECT_EQ(trace_row.substr(trace_row.size() - logged.size()), logged);
}

TEST(FaultCli, RepeatedFaultFlagsAreTheCommaForm) {
  const auto a = run_foresight(
      "simulate --pose 0.1,0,0 --duration 20 --fault left=0.85@5 --fault ir3=dead@2 --json");
  const auto b =
      run_foresight("simulate --pose 0.1,0,0 --duration 20 --fault left=0.85@5,ir3=dead@2 --json");
  const auto healthy = run_foresight("simulate --pose 0.1,0,0 --duration 20 --json");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["final_pose"], jb["final_pose"]);
  EXPECT_NE(ja["final_pose"], nlohmann::json::parse(healthy.out)["final_pose"]);
  EXPECT_EQ(ja["fault"]["text"], "left=0.85@5,ir3=dead@2");
  ASSERT_EQ(ja["fault"]["faults"].size(), 2u);
  EXPECT_EQ(ja["fault"]["faults"][1]["kind"], "ir_dead");
  EXPECT_EQ(ja["fault"]["faults"][1]["target"], "ir3");
  EXPECT_EQ(ja["fault"]["faults"][1]["onset_s"], 2.0);
  EXPECT_EQ(ja["fault"]["left_scale"], 0.85);
  EXPECT_EQ(nlohmann::json::parse(healthy.out)["fault"]["text"], "none");
}

TEST(FaultCli, PredictFromARunTimeAppliesTheOnsetsOfTheRun) {
  const auto mid_run = run_foresight(
      "predict --pose 0.1,0.1,20 --horizon 20 --samples 8 --fault left=0.85@60 --t0 50 --json");
  const auto shifted = run_foresight(
      "predict --pose 0.1,0.1,20 --horizon 20 --samples 8 --fault left=0.85@10 --json");
  const auto before = run_foresight(
      "predict --pose 0.1,0.1,20 --horizon 20 --samples 8 --fault left=0.85@60 --json");
  const auto healthy = run_foresight("predict --pose 0.1,0.1,20 --horizon 20 --samples 8 --json");
  for (const auto* r : {&mid_run, &shifted, &before, &healthy})
    ASSERT_EQ(r->exit_code, 0) << r->err;
  const auto j = nlohmann::json::parse(mid_run.out);
  EXPECT_EQ(j["mean_m"], nlohmann::json::parse(shifted.out)["mean_m"]);
  EXPECT_EQ(j["t0_s"], 50.0);
  EXPECT_NE(j["mean_m"], nlohmann::json::parse(healthy.out)["mean_m"]);
  // From t = 0 the fault at 60 s lies beyond the 20 s horizon.
  EXPECT_EQ(nlohmann::json::parse(before.out)["mean_m"],
            nlohmann::json::parse(healthy.out)["mean_m"]);
}

class BadFaultInput : public ::testing::TestWithParam<test::BadCase> {};

TEST_P(BadFaultInput, ExitsTwoWithOneLineAndNoOutputFile) {
  test::ScratchDir dir;
  test::expect_bad_input_refused(dir, GetParam().args, GetParam().fragment);
  for (const char* name : {"r.tracking.csv", "r.onboard.csv"})
    EXPECT_FALSE(std::filesystem::exists(dir.file(name))) << name;
}

INSTANTIATE_TEST_SUITE_P(
    Faults, BadFaultInput,
    ::testing::Values(
        test::BadCase{"simulate --pose 0,0,0 --fault left=0.85@-1", "--fault"},
        test::BadCase{"simulate --pose 0,0,0 --fault left=0.85 --fault ir9=dead", "--fault"},
        test::BadCase{"simulate --pose 0,0,0 --fault bias=left:abc", "--fault"},
        test::BadCase{"predict --pose 0,0,0 --fault ir3=noisy:0", "--fault"},
        test::BadCase{"predict --pose 0,0,0 --t0 -1", "--t0"},
        test::BadCase{"predict --pose 0,0,0 --t0 nan", "--t0"},
        test::BadCase{"simulate --pose 0,0,0 --tracking-out DIR/r.tracking.csv --onboard-out "
                      "DIR/r.onboard.csv --dropout 1",
                      "--dropout"},
        test::BadCase{"simulate --pose 0,0,0 --tracking-out DIR/r.tracking.csv --tracking-rate 0",
                      "--tracking-rate"},
        test::BadCase{"simulate --pose 0,0,0 --tracking-out DIR/r.tracking.csv --onboard-out "
                      "DIR/r.tracking.csv",
                      "it is the same file as --tracking-out"},
        test::BadCase{"simulate --pose 0.5,0,0 --tracking-out DIR/r.tracking.csv --onboard-out "
                      "DIR/r.onboard.csv",
                      "outside the arena"}));

TEST(FaultCli, RefusesToWriteARunOverAnInput) {
  test::ScratchDir dir;
  const std::string cal =
      dir.write("cal.yaml", test::read_file(test::repo_path("calibration/epuck.yaml")));
  const std::string before = test::read_file(cal);
  const auto r =
      run_foresight("simulate --pose 0,0,0 --calibration " + quoted(cal) + " --tracking-out " +
                    quoted(cal) + " --onboard-out " + quoted(dir.file("r.onboard.csv")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(test::read_file(cal), before);
  EXPECT_FALSE(std::filesystem::exists(dir.file("r.onboard.csv")));
}

}  // namespace synthetic_run_cli
}  // namespace
}  // namespace foresight
