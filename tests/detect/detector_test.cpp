// The detector: windows and their seeds, determinism for any thread count, the scores'
// arithmetic, skipped windows, and detection of a fault in a run simulated by the model itself.
#include "foresight/detect/detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>

#include "foresight/core/error.hpp"
#include "foresight/detect/alarms.hpp"
#include "foresight/model/scene.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

DetectorSettings small_settings(int threads) {
  DetectorSettings s;
  s.period_s = 5.0;
  s.samples = 8;
  s.threads = threads;
  s.seed = 3;
  return s;
}

TEST(Detector, FindsAFaultInARunOfTheModelItself) {
  // Without the calibration's process noise: the run's own wheel gains would otherwise be a
  // draw of their own, and the thresholds below are for the narrow spread of the per-step noise.
  Scene scene = load_scene(SceneFiles{});
  scene.calibration.spread.process.clear();
  const auto sim = make_simulator(scene);
  const RobotTrack track = test::simulated_track(scene, 40.0, 40.0, 900);
  DetectorSettings s = small_settings(2);
  s.score = DetectionScore::distance;
  s.threshold = 0.01;
  const DetectionRun run = detect(*sim, track, s);
  ASSERT_EQ(run.windows.size(), 16u);
  double healthy_max = 0.0, faulty_sum = 0.0;
  int faulty_n = 0;
  for (const DetectionWindow& w : run.windows) {
    ASSERT_FALSE(w.skipped) << w.skip_reason;
    if (w.t1_s <= 40.0) healthy_max = std::max(healthy_max, w.distance_m);
    if (w.t0_s >= 40.0) faulty_sum += w.distance_m, ++faulty_n;
  }
  // The model explains its own healthy run to a few millimetres and not its faulty one.
  EXPECT_LT(healthy_max, 0.01);
  EXPECT_GT(faulty_sum / faulty_n, 3.0 * healthy_max);
  ASSERT_TRUE(run.first_alarm_s.has_value());
  EXPECT_GT(*run.first_alarm_s, 40.0);
}

TEST(Detector, WindowsFollowThePeriodAndHaveTheirOwnSeeds) {
  const Scene scene = load_scene(SceneFiles{});
  const auto sim = make_simulator(scene);
  const RobotTrack track = test::simulated_track(scene, 40.0, 40.0, 900);
  DetectorSettings s = small_settings(1);
  s.period_s = 7.5;
  s.start_s = 1.0;
  const DetectionRun run = detect(*sim, track, s);
  ASSERT_EQ(run.windows.size(), 10u);  // 1 + 10 * 7.5 = 76 <= 80 < 83.5
  std::set<std::uint64_t> seeds;
  for (std::size_t i = 0; i < run.windows.size(); ++i) {
    EXPECT_DOUBLE_EQ(run.windows[i].t0_s, 1.0 + 7.5 * double(i));
    EXPECT_DOUBLE_EQ(run.windows[i].t1_s, 8.5 + 7.5 * double(i));
    EXPECT_EQ(run.windows[i].seed, window_seed(3, int(i)));
    seeds.insert(run.windows[i].seed);
  }
  EXPECT_EQ(seeds.size(), run.windows.size());
  EXPECT_DOUBLE_EQ(run.horizon_s, 7.5);
}

TEST(Detector, IsBitIdenticalForAnyThreadCount) {
  const Scene scene = load_scene(SceneFiles{});
  const auto sim = make_simulator(scene);
  const RobotTrack track = test::simulated_track(scene, 40.0, 40.0, 900);
  const DetectionRun one = detect(*sim, track, small_settings(1));
  const DetectionRun three = detect(*sim, track, small_settings(3));
  ASSERT_EQ(one.windows.size(), three.windows.size());
  for (std::size_t i = 0; i < one.windows.size(); ++i) {
    const DetectionWindow &a = one.windows[i], &b = three.windows[i];
    EXPECT_EQ(std::memcmp(&a.predicted_mean_m, &b.predicted_mean_m, sizeof a.predicted_mean_m), 0);
    EXPECT_EQ(std::memcmp(&a.predicted_cov_m2, &b.predicted_cov_m2, sizeof a.predicted_cov_m2), 0);
    EXPECT_EQ(std::memcmp(&a.mahalanobis, &b.mahalanobis, sizeof a.mahalanobis), 0);
  }
}

TEST(Detector, SkipsWindowsWithoutTrackingAndSaysWhy) {
  const Scene scene = load_scene(SceneFiles{});
  const auto sim = make_simulator(scene);
  RobotTrack track = test::simulated_track(scene, 40.0, 40.0, 900);
  // Drop 12.0 .. 13.0 s (a 1.01 s gap around the end of window 1, t1 = 10 s is kept).
  RobotTrack gappy;
  gappy.source = "gappy";
  for (std::size_t i = 0; i < track.size(); ++i) {
    if (track.t_s[i] > 11.995 && track.t_s[i] < 13.005) continue;
    gappy.t_s.push_back(track.t_s[i]);
    gappy.pose.push_back(track.pose[i]);
  }
  DetectorSettings s = small_settings(2);
  s.period_s = 2.5;  // windows end at 10, 12.5, 15: the one ending at 12.5 s lacks its end
  const DetectionRun run = detect(*sim, gappy, s);
  std::vector<const DetectionWindow*> skipped;
  for (const DetectionWindow& w : run.windows) {
    if (!w.skipped) continue;
    skipped.push_back(&w);
    EXPECT_FALSE(w.fault);
  }
  // The window ending at 12.5 s and the one starting there.
  ASSERT_EQ(skipped.size(), 2u);
  EXPECT_DOUBLE_EQ(skipped[0]->t1_s, 12.5);
  EXPECT_NE(skipped[0]->skip_reason.find("no pose at t1 = 12.5 s: not tracked from 11.99 s"),
            std::string::npos)
      << skipped[0]->skip_reason;
  EXPECT_DOUBLE_EQ(skipped[1]->t0_s, 12.5);
  EXPECT_NE(skipped[1]->skip_reason.find("no pose at t0 = 12.5 s"), std::string::npos)
      << skipped[1]->skip_reason;
  // A longer bridged gap brings them back.
  s.max_gap_s = 1.5;
  for (const DetectionWindow& w : detect(*sim, gappy, s).windows) EXPECT_FALSE(w.skipped);
}

TEST(Detector, SmoothsOverTheLastKScoredWindows) {
  DetectionRun run;
  const double d[] = {0.01, 0.03, 0.05, 0.0, 0.07};
  for (int i = 0; i < 5; ++i) {
    DetectionWindow w;
    w.index = i;
    w.t0_s = 10.0 * i;
    w.t1_s = w.t0_s + 10.0;
    w.distance_m = d[i];
    w.mahalanobis = 100.0 * d[i];
    w.skipped = i == 3;
    run.windows.push_back(w);
  }
  rescore(run, 2, DetectionScore::smoothed, 0.05);
  EXPECT_DOUBLE_EQ(run.windows[0].smoothed_m, 0.01);
  EXPECT_DOUBLE_EQ(run.windows[1].smoothed_m, 0.02);
  EXPECT_DOUBLE_EQ(run.windows[2].smoothed_m, 0.04);
  EXPECT_DOUBLE_EQ(run.windows[4].smoothed_m, 0.07);  // its predecessor was skipped
  EXPECT_FALSE(run.windows[2].fault);
  EXPECT_TRUE(run.windows[4].fault);
  ASSERT_TRUE(run.first_alarm_s.has_value());
  EXPECT_DOUBLE_EQ(*run.first_alarm_s, 50.0);
  rescore(run, 1, DetectionScore::mahalanobis, 5.0);
  EXPECT_DOUBLE_EQ(run.windows[2].score, 5.0);
  EXPECT_TRUE(run.windows[2].fault);  // >= threshold
  EXPECT_DOUBLE_EQ(*run.first_alarm_s, 30.0);
}

TEST(Detector, MahalanobisUsesThePredictedCovariancePlusTheNoiseFloor) {
  const std::array<std::array<double, 2>, 2> cov{{{4e-4, 0.0}, {0.0, 1e-4}}};
  // 2 cm along x against a 2 cm standard deviation: 1; 2 cm along y against 1 cm: 2.
  EXPECT_NEAR(mahalanobis_distance({0.02, 0.0}, {0.0, 0.0}, cov, 1e-9), 1.0, 1e-9);
  EXPECT_NEAR(mahalanobis_distance({0.0, 0.02}, {0.0, 0.0}, cov, 1e-9), 2.0, 1e-9);
  // A degenerate prediction: only the floor remains.
  const std::array<std::array<double, 2>, 2> zero{};
  EXPECT_NEAR(mahalanobis_distance({0.003, 0.004}, {0.0, 0.0}, zero, 1e-3), 5.0, 1e-12);
  // Correlation: along the long axis of a thin ellipse the distance is small.
  const std::array<std::array<double, 2>, 2> thin{{{1e-4, 0.99e-4}, {0.99e-4, 1e-4}}};
  EXPECT_LT(mahalanobis_distance({0.01, 0.01}, {0, 0}, thin, 1e-9),
            mahalanobis_distance({0.01, -0.01}, {0, 0}, thin, 1e-9) / 10.0);
}

TEST(Detector, RefusesBadSettingsAndShortRuns) {
  DetectorSettings s;
  s.period_s = 0.0;
  EXPECT_THROW(validate(s), InputError);
  s.period_s = 0.015;  // not a whole number of 10 ms steps
  EXPECT_THROW(validate(s), InputError);
  s = DetectorSettings{};
  s.smooth_windows = 0;
  EXPECT_THROW(validate(s), InputError);
  s = DetectorSettings{};
  s.threshold = std::nan("");
  EXPECT_THROW(validate(s), InputError);
  s = DetectorSettings{};
  s.position_noise_m = 0.0;
  EXPECT_THROW(validate(s), InputError);
  EXPECT_NO_THROW(validate(DetectorSettings{}));

  const Scene scene = load_scene(SceneFiles{});
  const auto sim = make_simulator(scene);
  RobotTrack short_run;
  short_run.source = "short.csv";
  short_run.t_s = {0.0, 4.0};
  short_run.pose = {{0, 0, 0}, {0.1, 0, 0}};
  try {
    detect(*sim, short_run, DetectorSettings{});
    FAIL() << "a run shorter than one period was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("short.csv: "), std::string::npos) << e.what();
  }
}

TEST(Detector, RefusesARunNoneOfWhoseWindowsCouldBeEvaluated) {
  const Scene scene = load_scene(SceneFiles{});
  const auto sim = make_simulator(scene);
  // 30 s of frames, all outside the arena: every window's start is refused.
  RobotTrack outside;
  outside.source = "outside.csv";
  for (int i = 0; i <= 3000; ++i) {
    outside.t_s.push_back(0.01 * i);
    outside.pose.push_back({2.0, 0.0, 0.0});
  }
  const std::string m = test::error_of([&] { detect(*sim, outside, DetectorSettings{}); });
  EXPECT_EQ(m.rfind("outside.csv: no window could be evaluated", 0), 0u) << m;
  // Two frames 30 s apart: no pose within any window's reach (gaps over max_gap_s).
  RobotTrack sparse;
  sparse.source = "sparse.csv";
  sparse.t_s = {0.0, 30.0};
  sparse.pose = {{0, 0, 0}, {0.1, 0, 0}};
  EXPECT_NE(test::error_of([&] {
              detect(*sim, sparse, DetectorSettings{});
            }).find("sparse.csv: no window could be evaluated"),
            std::string::npos);
}

/// Flagged healthy windows over 30 healthy 2-minute runs (an hour) that `truth` makes, predicted
/// by `model` at a 10 s period with the surprise threshold of `rate_per_h`.
RunAlarms alarms_over_an_hour(const Scene& truth, const Scene& model, double rate_per_h) {
  const auto sim = make_simulator(model);
  DetectorSettings s;
  s.period_s = 10.0;
  s.samples = 100;
  s.threshold = surprise_threshold(rate_per_h, s.period_s);
  s.keep_endpoints = false;
  RunAlarms total;
  for (int i = 0; i < 30; ++i) {
    const double a = 0.7 * i;
    const RobotTrack run = test::model_run(truth, {0.15 * std::cos(a), 0.15 * std::sin(a), 2.0 * a},
                                           120.0, 500 + i, 0.25e-3, 2.6e-3);
    const RunAlarms r = run_alarms(detect(*sim, run, s), std::nullopt);
    total.healthy_windows += r.healthy_windows;
    total.false_alarm_windows += r.false_alarm_windows;
    total.false_alarm_episodes += r.false_alarm_episodes;
    total.healthy_s += r.healthy_s;
  }
  return total;
}

// Normal gains: with Student-t gains (tail_dof > 0) the rate is right on average over many
// runs, but 30 runs, each holding its gains for 12 windows, mostly give fewer alarms (a few runs
// far out carry the rest), which makes a poor test of the rate itself.
TEST(Detector, AThresholdFromAFalseAlarmRateGivesThatRateOnHealthyRunsTheModelMakes) {
  FORESIGHT_STATISTICAL_TEST();
  const Scene scene = test::minimal_scene_with({0.004, 0.2, 0.0, 0});
  // 18 alarms an hour at 10 s: each healthy window flagged with probability 0.05; over 360
  // windows, 18 expected, and 8 to 30 with probability above 0.998 (binomial).
  const RunAlarms at_18 = alarms_over_an_hour(scene, scene, 18.0);
  ASSERT_EQ(at_18.healthy_windows, 360);
  EXPECT_GE(at_18.false_alarm_windows, 8);
  EXPECT_LE(at_18.false_alarm_windows, 30);
  // 3.6 an hour: p = 0.01 a window, 3.6 expected; at most 10 with probability above 0.998.
  EXPECT_LE(alarms_over_an_hour(scene, scene, 3.6).false_alarm_windows, 10);
  // A model narrower than the runs raises many more.
  const RunAlarms narrow =
      alarms_over_an_hour(scene, test::minimal_scene_with({0.0005, 0.02, 0.0, 0}), 18.0);
  EXPECT_GT(narrow.false_alarm_windows, 60);
}

TEST(Detector, SurpriseThresholdIsMinusLog10OfTheWindowsShareOfTheRate) {
  EXPECT_DOUBLE_EQ(surprise_threshold(1.0, 10.0), -std::log10(10.0 / 3600.0));
  EXPECT_DOUBLE_EQ(surprise_threshold(36.0, 5.0), -std::log10(0.05));
  for (const double bad : {0.0, -1.0, std::nan(""), double(INFINITY), 1000.0})
    EXPECT_THROW(surprise_threshold(bad, 10.0), FieldError) << bad;
}

TEST(Detector, ScoreNamesRoundTrip) {
  for (DetectionScore s : {DetectionScore::distance, DetectionScore::smoothed,
                           DetectionScore::mahalanobis, DetectionScore::surprise})
    EXPECT_EQ(parse_detection_score(to_string(s)), s);
  EXPECT_THROW(parse_detection_score("mean"), InputError);
  EXPECT_TRUE(score_in_metres(DetectionScore::smoothed));
  EXPECT_FALSE(score_in_metres(DetectionScore::mahalanobis));
}

}  // namespace
}  // namespace foresight
