// Fitting the process noise (spread_fit.hpp): on runs the model makes with a known noise, the
// fit finds that noise again, and its predictions cover the runs as they should; the placed
// start's spread; too few windows refused.
#include "foresight/calibrate/spread_fit.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <nlohmann/json.hpp>

#include "core/rng.hpp"
#include "foresight/core/error.hpp"
#include "foresight/model/calibration.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

constexpr double kJitterM = 0.25e-3, kJitterRad = 2.6e-3;

/// `count` healthy runs of 60 s that `scene` makes, from starts spread over the arena.
std::vector<LabelledTrack> model_runs(const Scene& scene, int count) {
  std::vector<LabelledTrack> runs;
  Rng rng(21, 0);
  for (int i = 0; i < count; ++i) {
    const double r = 0.2 * rng.uniform01(), a = 2.0 * M_PI * rng.uniform01();
    const Pose2 start{r * std::cos(a), r * std::sin(a), M_PI * (2.0 * rng.uniform01() - 1.0)};
    runs.push_back({test::model_run(scene, start, 60.0, 100 + i, kJitterM, kJitterRad,
                                    "run" + std::to_string(i)),
                    std::nullopt});
  }
  return runs;
}

SpreadSettings settings() {
  SpreadSettings s;
  s.samples = 40;
  s.start_position_sd_m = kJitterM;
  s.start_heading_sd_rad = kJitterRad;
  s.observation_sd_m = kJitterM;
  return s;
}

// Ten runs draw ten pairs of wheel gains (one per run, held over its six windows): their
// spread is known to about +-25 %, hence the tolerances.
TEST(SpreadFit, RecoversTheProcessNoiseOfRunsTheModelMakes) {
  FORESIGHT_STATISTICAL_TEST();
  const ProcessNoise truth{0.006, 0.15, 0.0, 0};
  const std::vector<SpreadWindow> windows =
      healthy_windows(model_runs(test::minimal_scene_with(truth), 10), {10.0}, 0.2);
  ASSERT_EQ(windows.size(), 60u);
  const Scene model = test::minimal_scene_with({});
  const SpreadFit fit = fit_spread(model, windows, settings(), "model runs");
  EXPECT_GT(fit.best.noise.wheel_gain_sd, 0.6 * truth.wheel_gain_sd);
  EXPECT_LT(fit.best.noise.wheel_gain_sd, 1.6 * truth.wheel_gain_sd);
  // The IR gains matter only near walls, which these runs meet often enough.
  EXPECT_GT(fit.best.noise.ir_gain_sd, 0.5 * truth.ir_gain_sd);
  EXPECT_LT(fit.best.noise.ir_gain_sd, 2.0 * truth.ir_gain_sd);
  EXPECT_EQ(fit.best.noise.tail_dof, 0);
  // Fitted, the predictions cover the runs about as nominal; without noise they do not.
  EXPECT_GT(fit.best.summary.coverage[1], 0.75);
  const SpreadEvaluation none = evaluate_spread(model, ProcessNoise{}, windows, settings());
  EXPECT_LT(none.summary.coverage[1], 0.6);
  EXPECT_GT(fit.best.mean_log_score, none.mean_log_score);
}

TEST(SpreadFit, FindsLittleNoiseWhereTheRunsHaveNone) {
  FORESIGHT_STATISTICAL_TEST();
  const std::vector<SpreadWindow> windows =
      healthy_windows(model_runs(test::minimal_scene_with({}), 6), {10.0}, 0.2);
  const SpreadFit fit = fit_spread(test::minimal_scene_with({}), windows, settings(), "model runs");
  EXPECT_LT(fit.best.noise.wheel_gain_sd, 0.0025);
}

// Cheap enough for the sanitizer build: the whole fit (grid, line searches, every window) on one
// run's twelve 5 s windows with few rollouts gives the same bits on one thread as on two.
TEST(SpreadFit, IsTheSameBitsOnOneThreadAsOnTwo) {
  const std::vector<SpreadWindow> windows =
      healthy_windows(model_runs(test::minimal_scene_with({0.006, 0.15, 0.0, 0}), 1), {5.0}, 0.2);
  ASSERT_EQ(windows.size(), 12u);
  SpreadSettings s = settings();
  s.samples = 3;
  s.threads = 1;
  const SpreadFit one = fit_spread(test::minimal_scene_with({}), windows, s, "model runs");
  s.threads = 2;
  const SpreadFit two = fit_spread(test::minimal_scene_with({}), windows, s, "model runs");
  ASSERT_EQ(one.tried.size(), two.tried.size());
  EXPECT_GT(one.tried.size(), 4u);
  for (std::size_t i = 0; i < one.tried.size(); ++i)
    EXPECT_EQ(test::double_bits(one.tried[i].mean_log_score),
              test::double_bits(two.tried[i].mean_log_score))
        << i;
  EXPECT_EQ(test::double_bits(one.best.noise.wheel_gain_sd),
            test::double_bits(two.best.noise.wheel_gain_sd));
  ASSERT_EQ(one.best.scores.size(), windows.size());
  EXPECT_TRUE(std::isfinite(one.best.mean_log_score));
}

TEST(SpreadFit, WindowsEndAtTheFaultOnset) {
  std::vector<LabelledTrack> runs = model_runs(test::minimal_scene_with({}), 1);
  runs[0].onset_s = 35.0;
  const std::vector<SpreadWindow> w = healthy_windows(runs, {10.0, 5.0}, 0.2);
  // 10 s windows ending by 35 s: 3; 5 s windows: 7.
  ASSERT_EQ(w.size(), 10u);
  for (const SpreadWindow& x : w) EXPECT_LE(x.t0_s + x.horizon_s, 35.0 + 1e-9);
}

TEST(SpreadFit, RefusesTooFewWindows) {
  const std::vector<SpreadWindow> windows =
      healthy_windows(model_runs(test::minimal_scene_with({}), 1), {10.0}, 0.2);
  const std::string m = test::error_of(
      [&] { fit_spread(test::minimal_scene_with({}), windows, settings(), "few.csv"); });
  EXPECT_EQ(m.rfind("few.csv: ", 0), 0u) << m;
}

TEST(SpreadFit, PlacedStartSpreadIsTheStartsScatterLessTheTrackingNoise) {
  Rng rng(5, 0);
  std::vector<Pose2> starts;
  for (int i = 0; i < 400; ++i)
    starts.push_back(
        {0.2 + 0.002 * rng.normal(), -0.2 + 0.002 * rng.normal(), 0.78 + 0.02 * rng.normal()});
  const auto s = placed_start_spread(starts, 0.001, 0.01, "starts");
  EXPECT_NEAR(s[0], std::sqrt(0.002 * 0.002 - 0.001 * 0.001), 0.0002);
  EXPECT_NEAR(s[1], std::sqrt(0.02 * 0.02 - 0.01 * 0.01), 0.002);
  EXPECT_NE(test::error_of([&] {
              placed_start_spread({starts[0], starts[1]}, 0.0, 0.0, "two.csv");
            }).find("two.csv"),
            std::string::npos);
}

// Cheap enough for the sanitizer build: each candidate tail is fitted, and the fit kept is the
// one whose windows' p-values are closest to uniform.
TEST(SpreadFit, KeepsTheTailWhosePValuesAreClosestToUniform) {
  const std::vector<SpreadWindow> windows =
      healthy_windows(model_runs(test::minimal_scene_with({0.006, 0.15, 0.0, 1.5}), 1), {5.0}, 0.2);
  SpreadSettings s = settings();
  s.samples = 3;
  const SpreadTailFit fit =
      fit_spread_and_tail(test::minimal_scene_with({}), windows, s, {0.0, 1.5, 4.0}, "model runs");
  ASSERT_EQ(fit.tails.size(), 3u);
  double least = INFINITY;
  for (const TailTrial& t : fit.tails) {
    least = std::min(least, t.best.summary.p_value_cramer_von_mises);
    EXPECT_EQ(t.best.noise.tail_dof, t.tail_dof);
    EXPECT_TRUE(t.best.scores.empty());
  }
  EXPECT_EQ(fit.fit.best.summary.p_value_cramer_von_mises, least);
  ASSERT_EQ(fit.fit.best.scores.size(), windows.size());
  for (const std::vector<double>& bad : {std::vector<double>{}, std::vector<double>{31.0}}) {
    const std::string m = test::error_of(
        [&] { fit_spread_and_tail(test::minimal_scene_with({}), windows, s, bad, "model runs"); });
    EXPECT_NE(m.find("tail_dof"), std::string::npos) << m;
  }
}

// The command with --tail-dof auto (its default): every candidate tail fitted and listed, the
// one written the one whose p-values are closest to uniform, and the file loads with it.
TEST(CalibrateSpreadCommand, ChoosesTheTailAndWritesIt) {
  // Eight fits: about 3 s here, ten times that sanitized, where the choice itself is
  // SpreadFit.KeepsTheTailWhosePValuesAreClosestToUniform's.
  if (test::under_sanitizers()) GTEST_SKIP() << "eight fits are the Release suite's";
  test::ScratchDir dir;
  std::string args =
      "calibrate spread --samples 3 --periods 10 --json --out " + test::quoted(dir.file("c.yaml"));
  for (int i = 0; i < 5; ++i)
    args += " --repeats " + test::quoted(test::repo_path("data/sample/repeats/healthy_0" +
                                                         std::to_string(i) + ".tracking.csv"));
  const test::CommandResult r = test::run_foresight(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json& tails = j.at("tails");
  ASSERT_EQ(tails.size(), std::size(kTailDofCandidates));
  double least = INFINITY, least_dof = -1.0;
  for (std::size_t i = 0; i < tails.size(); ++i) {
    EXPECT_EQ(tails[i].at("tail_dof").get<double>(), kTailDofCandidates[i]);
    const double d = tails[i].at("fitted").at("p_value_cramer_von_mises").get<double>();
    if (d < least) least = d, least_dof = kTailDofCandidates[i];
  }
  EXPECT_EQ(j.at("parameters").at("tail_dof").get<double>(), least_dof);
  const Calibration written = load_calibration(dir.file("c.yaml"));
  EXPECT_EQ(written.spread.process_for("minimal").tail_dof, least_dof);
}

}  // namespace
}  // namespace foresight
