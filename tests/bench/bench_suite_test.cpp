#include "suite/bench_suite.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "foresight/core/error.hpp"
#include "foresight/model/scene.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "foresight/track/floor_track.hpp"
#include "support/bench_support.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

/// A simulator whose every rollout drives straight along +x at `speed_m_s`, whatever the seed.
class StraightLine final : public Simulator {
 public:
  explicit StraightLine(double speed_m_s) : speed_(speed_m_s) {}
  Pose2 rollout(const StartPose& from, std::int64_t steps, std::uint64_t, std::uint64_t,
                std::vector<TraceRow>* trace) const override {
    const Pose2& start = from.pose;
    Pose2 p = start;
    for (std::int64_t k = 0; k < steps; ++k) {
      p.x_m = start.x_m + speed_ * double(k + 1) * kControlPeriodS;
      if (trace != nullptr) trace->push_back({k + 1, p, {}, {}});
    }
    return p;
  }
  void check_start(const Pose2&) const override {}

 private:
  double speed_;
};

/// A repeat observed at t = 0 at (0, y0) and at t = 5 s at (x5, y0).
BenchRun observed_run(double y0, double x5) {
  BenchRun run;
  run.track.source = "synthetic";
  run.track.t_s = {0.0, 5.0};
  run.track.pose = {{0.0, y0, 0.0}, {x5, y0, 0.0}};
  return run;
}

TEST(BenchSuite, MeasuresEveryLevelAndSaysWhyOneIsUnavailable) {
  Scene base = load_scene(SceneFiles{});
  base.calibration.has_ir_ray = false;  // the ray levels cannot be built from this calibration
  BenchData data;
  data.directory = "synthetic";
  data.repeats = {observed_run(-0.002, 0.103), observed_run(0.002, 0.105)};
  BenchSettings s = test::quick_speed_settings();
  s.accuracy_samples = 4;
  s.endpoint_times_s = {5.0};
  s.measure_detection = false;
  std::vector<std::string> seen;
  const BenchReport r =
      run_bench_suite(base, select_bench_levels("minimal,raycast"), data, s, "none",
                      [&](const LevelResult& l) { seen.push_back(l.name); });
  EXPECT_EQ(seen, (std::vector<std::string>{"minimal", "raycast"}));
  ASSERT_EQ(r.levels.size(), 2u);
  EXPECT_TRUE(r.levels[0].available);
  ASSERT_EQ(r.levels[0].seeds.size(), 3u);  // seeds 1, 2, 3 by default
  ASSERT_EQ(r.levels[0].seeds[0].endpoints.size(), 1u);
  EXPECT_FALSE(r.levels[1].available);
  EXPECT_NE(r.levels[1].unavailable_reason.find("ir_ray"), std::string::npos)
      << r.levels[1].unavailable_reason;
  EXPECT_TRUE(r.scaling.empty());
  EXPECT_EQ(r.data_directory, "synthetic");
  EXPECT_GT(r.machine_before.hardware_threads, 0);
}

TEST(BenchSuite, FaultOnsetComesFromTheFileName) {
  EXPECT_EQ(fault_onset_from_name("fault_at_60s_a.tracking.csv"), 60.0);
  EXPECT_EQ(fault_onset_from_name("run_fault_at_12.5s.tracking.csv"), 12.5);
  EXPECT_FALSE(fault_onset_from_name("healthy_a.tracking.csv").has_value());
  EXPECT_FALSE(fault_onset_from_name("fault_at_s.tracking.csv").has_value());
}

TEST(BenchSuite, LevelsCoverThePresetsAndEachAxis) {
  const std::vector<BenchLevel> levels = bench_levels();
  std::set<std::string> names, axes;
  std::set<int> rays;
  for (const BenchLevel& l : levels) {
    EXPECT_TRUE(names.insert(l.name).second) << "duplicate level " << l.name;
    EXPECT_EQ(l.fidelity.name, l.name);
    EXPECT_NO_THROW(validate(l.fidelity, l.name));
    axes.insert(l.axis);
    if (l.fidelity.sensor == SensorModel::ray && l.fidelity.dynamics == Dynamics::kinematic)
      rays.insert(l.fidelity.rays_per_sensor);
  }
  for (const char* preset : {"minimal", "raycast", "dynamic"})
    EXPECT_TRUE(names.count(preset)) << preset;
  for (const char* axis : {"rays_per_sensor", "dt_s", "substeps", "solver_iterations",
                           "sensor_refresh_hz", "dynamics"})
    EXPECT_TRUE(axes.count(axis)) << axis;
  EXPECT_EQ(rays, (std::set<int>{1, 3, 5, 7}));
  EXPECT_EQ(select_bench_levels("minimal,dynamic").size(), 2u);
  EXPECT_THROW(select_bench_levels("minimal,warp_drive"), InputError);
}

TEST(BenchSuite, EndpointErrorAndLogLikelihoodOfAKnownPrediction) {
  // Predicted: every rollout ends at (0.1, y_start) after 5 s (zero spread). Observed: runs at
  // y = -0.002 and +0.002 (mean start y = 0), ending at x = 0.103 and 0.105.
  BenchData data;
  data.repeats = {observed_run(-0.002, 0.103), observed_run(0.002, 0.105)};
  BenchSettings s;
  s.endpoint_times_s = {5.0};
  s.accuracy_samples = 3;
  s.position_noise_m = 0.01;
  const std::vector<EndpointAccuracy> e = measure_endpoints(StraightLine(0.02), data, s);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].observed_runs, 2);
  EXPECT_NEAR(e[0].predicted_mean_m[0], 0.1, 1e-12);
  EXPECT_NEAR(e[0].observed_mean_m[0], 0.104, 1e-12);
  EXPECT_NEAR(e[0].error_m, 0.004, 1e-12);
  // log N(d; 0, sigma^2 I) = -log(2 pi) - log(sigma^2) - |d|^2 / (2 sigma^2), d = (0.003 | 0.005,
  // -+0.002)
  const double var = 1e-4;
  const double expected =
      -std::log(2 * M_PI) - std::log(var) -
      ((0.003 * 0.003 + 0.002 * 0.002) + (0.005 * 0.005 + 0.002 * 0.002)) / 2.0 / (2.0 * var);
  EXPECT_NEAR(e[0].log_likelihood, expected, 1e-9);
}

TEST(BenchSuite, SlowLevelsAreScaledToTheBudget) {
  BenchSettings s;  // 100 speed samples, 100 accuracy, 20 detection; 20 s budget
  const std::int64_t long_steps = 144000;
  const LevelWork fast = plan_level_work(s, s.level_budget_s, 200e-9, long_steps);
  EXPECT_EQ(fast.speed_samples, 100);
  EXPECT_EQ(fast.accuracy_samples, 100);
  EXPECT_EQ(fast.detection_samples, 20);
  const LevelWork mid = plan_level_work(s, s.level_budget_s, 10e-6, long_steps);
  EXPECT_LT(mid.detection_samples, 20);
  EXPECT_GE(mid.detection_samples, 2);
  // A detection prediction of `mid` fits half the budget.
  EXPECT_LE(double(mid.detection_samples) * double(long_steps) * 10e-6, 0.5 * s.level_budget_s);
  const LevelWork slow = plan_level_work(s, s.level_budget_s, 1e-3, long_steps);
  EXPECT_EQ(slow.speed_samples, 2);
  EXPECT_EQ(slow.accuracy_samples, 10);
  EXPECT_EQ(slow.detection_samples, 0);
  EXPECT_NE(slow.detection_note.find("budget"), std::string::npos);
  EXPECT_EQ(plan_level_work(s, 0.0, 1e-3, long_steps).accuracy_samples, 100);
  EXPECT_GT(plan_level_work(s, s.preset_budget_s, 10e-6, long_steps).detection_samples,
            mid.detection_samples);
}

TEST(BenchSuite, MeasuresTheSampleDataAndReadsItsJsonBack) {
  const Scene scene = load_scene(SceneFiles{});
  const BenchData data = load_bench_data(test::repo_path("data/sample"), "epuck", UpAxis::y,
                                         scene.calibration.tracking);
  EXPECT_EQ(data.repeats.size(), 5u);
  ASSERT_EQ(data.long_runs.size(), 1u);
  EXPECT_EQ(data.long_runs[0].onset_s, 60.0);
  BenchSettings s;
  s.speed_samples = 4;
  s.min_timing_s = 0.0;
  s.accuracy_samples = 10;
  s.detection_samples = 4;
  s.detection_periods_s = {10.0};
  const auto sim = make_simulator(scene);
  BenchReport report;
  report.settings = s;
  report.levels.push_back(measure_level(bench_levels().front(), *sim, data, s));
  const LevelResult& r = report.levels.front();
  ASSERT_EQ(r.speed.size(), 2u);
  EXPECT_GT(r.speed_on(1)->rollouts_per_s, 0.0);
  EXPECT_NEAR(r.speed_on(1)->realtime_factor, r.speed_on(1)->rollouts_per_s * 10.0,
              1e-6 * r.speed_on(1)->realtime_factor);
  ASSERT_EQ(r.seeds.size(), 3u);
  const SeedAccuracy& first = r.seeds.front();
  ASSERT_EQ(first.endpoints.size(), 4u);
  // the minimal model is within a few cm of the repeats
  EXPECT_LT(r.endpoint_error_m().mean, 0.05);
  ASSERT_EQ(first.detection.size(), 1u);
  ASSERT_TRUE(first.detection[0].available) << first.detection[0].reason;
  EXPECT_GT(first.detection[0].curve.positives, 0);
  EXPECT_GT(first.detection[0].curve.negatives, 0);
  EXPECT_GE(r.auc().mean, 0.0);
  EXPECT_LE(r.auc().mean, 1.0);

  const test::ScratchDir dir;
  report.levels.front().fidelity.solver_iterations = 3;  // every axis is read back, this one too
  write_file_atomically(dir.file("bench.json"), bench_json(report));
  const std::vector<LevelResult> back = read_bench_levels(dir.file("bench.json"));
  ASSERT_EQ(back.size(), 1u);
  const auto axes = [](const Fidelity& f) {
    std::vector<std::string> v;
    visit_axes(f, [&v](const char*, const auto& x) {
      std::ostringstream s;
      s << x;
      v.push_back(s.str());
    });
    return v;
  };
  EXPECT_EQ(axes(back[0].fidelity), axes(r.fidelity));
  EXPECT_EQ(back[0].name, "minimal");
  EXPECT_EQ(back[0].speed_on(1)->wall_s, r.speed_on(1)->wall_s);
  ASSERT_EQ(back[0].seeds.size(), r.seeds.size());
  for (std::size_t k = 0; k < r.seeds.size(); ++k) {
    EXPECT_EQ(back[0].seeds[k].seed, r.seeds[k].seed);
    EXPECT_EQ(back[0].seeds[k].endpoint_error_m(), r.seeds[k].endpoint_error_m()) << k;
    EXPECT_EQ(back[0].seeds[k].auc(), r.seeds[k].auc()) << k;
  }
  EXPECT_EQ(back[0].endpoint_error_m().mean, r.endpoint_error_m().mean);
  EXPECT_EQ(back[0].endpoint_error_m().high, r.endpoint_error_m().high);
  EXPECT_EQ(back[0].work.accuracy_samples, r.work.accuracy_samples);
  // Each level's cost in units of `minimal`'s, measured in the same run.
  EXPECT_EQ(cost_relative_to_minimal(r, report), 1.0);
  LevelResult dearer = r;
  dearer.name = "raycast";
  for (SpeedResult& sp : dearer.speed) sp.cpu_ns_per_robot_step *= 23.0;
  EXPECT_NEAR(cost_relative_to_minimal(dearer, report), 23.0, 1e-12);
  BenchReport without_minimal;
  without_minimal.levels.push_back(dearer);
  EXPECT_TRUE(std::isnan(cost_relative_to_minimal(dearer, without_minimal)));
  EXPECT_NE(bench_json(report).find("\"cpu_relative_to_minimal\": 1.0"), std::string::npos);
  EXPECT_NE(bench_csv(report).find("\nminimal,preset,foresight,1,"), std::string::npos);
  EXPECT_NE(bench_markdown(report).find("| `minimal` |"), std::string::npos);
  EXPECT_THROW(read_bench_levels(dir.write("bad.json", "{\"levels\": [{}]}")), InputError);
}

TEST(BenchVerb, JsonHasTheContractFields) {
  const test::ScratchDir dir;
  const test::CommandResult r = test::run_foresight(
      "bench --data " + test::repo_path("data/sample") + " --out " + dir.path() +
      " --json --levels minimal --speed-samples 4 --min-timing 0 --samples 10 --detection-samples 4"
      " --periods 10 --scaling minimal --no-figure");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("levels").size(), 1u);
  const nlohmann::json& l = j["levels"][0];
  EXPECT_EQ(l.at("fidelity"), "minimal");
  EXPECT_GT(l.at("rollouts_per_s").get<double>(), 0.0);
  EXPECT_GT(l.at("realtime_factor").get<double>(), 0.0);
  EXPECT_GE(l.at("endpoint_error_m").get<double>(), 0.0);
  EXPECT_GE(l.at("auc").get<double>(), 0.0);
  EXPECT_FALSE(j.at("scaling").empty());
  for (const char* f : {"bench.csv", "bench.json", "bench.md", "scaling.csv"})
    EXPECT_TRUE(std::filesystem::is_regular_file(dir.file(f))) << f;
  // Without --runs the long runs' onsets come from their names, and the run says so.
  EXPECT_NE(r.err.find("taken from their file names"), std::string::npos) << r.err;
  EXPECT_EQ(j.at("long_runs_onsets_from"), "file names");
  EXPECT_TRUE(j.at("long_runs_manifest").is_null());
}

TEST(BenchVerb, MissingDataDirectoryIsBadInputAndWritesNothing) {
  const test::ScratchDir dir;
  const std::string out = dir.file("out");
  const test::CommandResult r = test::run_foresight("bench --data " + dir.file("no_such_dir") +
                                                    " --out " + out + " --levels minimal");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no_such_dir"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace foresight
