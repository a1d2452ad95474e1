// The forecast scores (forecast_score.hpp): p-values uniform on observations the model itself
// makes and not on a prediction that is too narrow, the tail model's reach below 1 / (N + 1),
// and the log and energy scores ranking a right spread above a wrong one.
#include "foresight/predict/forecast_score.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/rng.hpp"
#include "foresight/model/scene.hpp"
#include "foresight/predict/predictor.hpp"
#include "foresight/sim/make_simulator.hpp"

namespace foresight {
namespace {

/// The Kolmogorov-Smirnov statistic of `p` against the uniform distribution on [0, 1].
double ks_uniform(std::vector<double> p) {
  std::sort(p.begin(), p.end());
  const double n = double(p.size());
  double d = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    d = std::max({d, double(i + 1) / n - p[i], p[i] - double(i) / n});
  return d;
}

/// The KS statistic's critical value at level 0.001 for n samples (asymptotic).
double ks_critical_0_001(std::size_t n) { return 1.949 / std::sqrt(double(n)); }

/// The scene the tests predict with: the shipped calibration, with a process noise of its own
/// (the shipped one may change with recalibration; the property must hold for any).
Scene noisy_scene(const ProcessNoise& noise) {
  Scene scene = load_scene(SceneFiles{});
  scene.calibration.spread.present = true;
  scene.calibration.spread.process["minimal"] = noise;
  return scene;
}

constexpr double kTrackingSdM = 0.25e-3;
constexpr double kTrackingHeadingSdRad = 2.6e-3;

/// p-values of `trials` observations each made by one rollout of `truth` from a tracked start
/// (the true start jittered by the tracking), scored against `samples` rollouts of `model` from
/// the tracked start with the tracking's uncertainty.
std::vector<double> model_p_values(const Scene& truth, const Scene& model, int trials,
                                   int samples) {
  const auto real = make_simulator(truth);
  const auto predicted = make_simulator(model);
  Rng rng(7, 0);
  std::vector<double> p;
  for (int t = 0; t < trials; ++t) {
    // Starts spread over the arena, headings all round: near walls and in the open.
    const double r = 0.25 * std::sqrt(rng.uniform01()), a = 2.0 * M_PI * rng.uniform01();
    const Pose2 start{r * std::cos(a), r * std::sin(a), M_PI * (2.0 * rng.uniform01() - 1.0)};
    const Pose2 end = real->rollout(start, 500, 11, std::uint64_t(t), nullptr);
    const Pose2 tracked_start{start.x_m + kTrackingSdM * rng.normal(),
                              start.y_m + kTrackingSdM * rng.normal(),
                              start.theta_rad + kTrackingHeadingSdRad * rng.normal()};
    const std::array<double, 2> observed{end.x_m + kTrackingSdM * rng.normal(),
                                         end.y_m + kTrackingSdM * rng.normal()};
    PredictionRequest request{tracked_start, 5.0, samples, 1000 + std::uint64_t(t), 1};
    request.start_position_sd_m = kTrackingSdM;
    request.start_heading_sd_rad = kTrackingHeadingSdRad;
    const Prediction prediction = predict(*predicted, request);
    p.push_back(score_forecast(prediction.endpoints, observed, kTrackingSdM, rng.next()).p_value);
  }
  return p;
}

TEST(ForecastScore, PValuesAreUniformOnObservationsTheModelItselfMakes) {
  FORESIGHT_STATISTICAL_TEST();
  const ProcessNoise noise{0.004, 0.2, 0.0, 2};
  const Scene scene = noisy_scene(noise);
  const std::vector<double> p = model_p_values(scene, scene, 300, 100);
  EXPECT_LT(ks_uniform(p), ks_critical_0_001(p.size()));
  // The 90 % region covers about 90 % of the observations.
  const double covered =
      double(std::count_if(p.begin(), p.end(), [](double v) { return v >= 0.1; }));
  EXPECT_NEAR(covered / double(p.size()), 0.9, 0.06);
}

TEST(ForecastScore, PValuesPileUpNearZeroWhenThePredictionIsTooNarrow) {
  FORESIGHT_STATISTICAL_TEST();
  const Scene truth = noisy_scene({0.004, 0.2, 0.0, 2});
  const Scene narrow = noisy_scene({0.0005, 0.02, 0.0, 0});
  const std::vector<double> p = model_p_values(truth, narrow, 300, 100);
  EXPECT_GT(ks_uniform(p), ks_critical_0_001(p.size()));
  const double small = double(std::count_if(p.begin(), p.end(), [](double v) { return v < 0.1; }));
  EXPECT_GT(small / double(p.size()), 0.3);
}

/// Endpoints of a standard normal in 2-D, scaled by `sd_m`.
std::vector<Pose2> gaussian_endpoints(int n, double sd_m, std::uint64_t stream) {
  Rng rng(3, stream);
  std::vector<Pose2> e;
  for (int i = 0; i < n; ++i) e.push_back({sd_m * rng.normal(), sd_m * rng.normal(), 0.0});
  return e;
}

TEST(ForecastScore, TheTailReachesBelowOneOverNInProportionToHowFarOutTheObservationIs) {
  // A Gaussian's squared Mahalanobis distance is chi-square with 2 degrees of freedom:
  // P(q >= q0) = exp(-q0 / 2). With 200 rollouts the ranks alone stop at 1/201.
  const std::vector<Pose2> e = gaussian_endpoints(200, 0.01, 1);
  double previous = 1.0;
  for (const double target : {0.1, 0.01, 1e-3, 1e-4, 1e-6}) {
    const double r = 0.01 * std::sqrt(-2.0 * std::log(target));  // tracking noise negligible
    const double p = score_forecast(e, {r, 0.0}, 1e-6, 5).p_value;
    EXPECT_LT(p, previous);
    EXPECT_GT(p, target / 4.0) << target;
    EXPECT_LT(p, target * 4.0) << target;
    previous = p;
  }
}

TEST(ForecastScore, TailPValueCountsRanksInTheBodyAndIsMonotone) {
  std::vector<double> q;
  for (int i = 1; i <= 99; ++i) q.push_back(double(i));
  // Within the body: (1 + #{q_i >= q_o}) / (N + 1).
  EXPECT_DOUBLE_EQ(tail_p_value(q, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(tail_p_value(q, 50.0), 51.0 / 100.0);
  double previous = 1.0;
  for (double q0 = 0.0; q0 < 400.0; q0 += 3.7) {
    const double p = tail_p_value(q, q0);
    EXPECT_LE(p, previous) << q0;
    EXPECT_GT(p, 0.0) << q0;
    previous = p;
  }
}

TEST(ForecastScore, LogAndEnergyScoresPreferTheRightSpread) {
  // Observations from N(0, (10 mm)^2 I), scored against predictions of sd 10 mm (right),
  // 3 mm and 30 mm (wrong): the right one scores best on average.
  Rng rng(4, 0);
  double log_right = 0.0, log_narrow = 0.0, log_wide = 0.0;
  double energy_right = 0.0, energy_narrow = 0.0, energy_wide = 0.0;
  for (int t = 0; t < 200; ++t) {
    const std::array<double, 2> o{0.01 * rng.normal(), 0.01 * rng.normal()};
    const ForecastScore right = score_forecast(gaussian_endpoints(100, 0.01, t), o, 1e-4, t);
    const ForecastScore narrow = score_forecast(gaussian_endpoints(100, 0.003, t), o, 1e-4, t);
    const ForecastScore wide = score_forecast(gaussian_endpoints(100, 0.03, t), o, 1e-4, t);
    log_right += right.log_score, log_narrow += narrow.log_score, log_wide += wide.log_score;
    energy_right += right.energy_score_m, energy_narrow += narrow.energy_score_m;
    energy_wide += wide.energy_score_m;
  }
  EXPECT_GT(log_right, log_narrow);
  EXPECT_GT(log_right, log_wide);
  EXPECT_LT(energy_right, energy_narrow);
  EXPECT_LT(energy_right, energy_wide);
}

TEST(ForecastScore, SummaryCountsCoverageAtTheNominalLevels) {
  std::vector<ForecastScore> s(4);
  s[0].p_value = 0.7;
  s[1].p_value = 0.3;
  s[2].p_value = 0.05;
  s[3].p_value = 0.001;
  for (int i = 0; i < 4; ++i) s[i].mahalanobis = double(i + 1);
  const ForecastSummary f = summarise_forecasts(s);
  EXPECT_EQ(f.count, 4);
  EXPECT_DOUBLE_EQ(f.coverage[0], 0.25);  // p >= 0.5
  EXPECT_DOUBLE_EQ(f.coverage[1], 0.5);   // p >= 0.1
  EXPECT_DOUBLE_EQ(f.coverage[2], 0.75);  // p >= 0.01
  EXPECT_DOUBLE_EQ(f.max_mahalanobis, 4.0);
}

// The Cramer-von Mises distance of the p-values from uniform: T / n with
// T = 1 / (12 n) + sum (p_(i) - (2 i - 1) / (2 n))^2, whatever the order they come in.
TEST(ForecastSummary, MeasuresHowFarThePValuesAreFromUniform) {
  const auto cvm = [](std::vector<double> p) {
    std::vector<ForecastScore> s;
    for (const double v : p) s.push_back({0.0, 0.0, v, 0.0, 0.0});
    return summarise_forecasts(s).p_value_cramer_von_mises;
  };
  // The midpoints of four equal bins: T = 1 / 48, the least any four values can give.
  EXPECT_DOUBLE_EQ(cvm({0.875, 0.125, 0.625, 0.375}), 1.0 / 48.0 / 4.0);
  // All at 1 (a spread far too wide): T = 1/48 + (7/8)^2 + (5/8)^2 + (3/8)^2 + (1/8)^2.
  EXPECT_DOUBLE_EQ(cvm({1.0, 1.0, 1.0, 1.0}), (1.0 / 48.0 + 84.0 / 64.0) / 4.0);
  EXPECT_GT(cvm({0.01, 0.02, 0.03, 0.04}), cvm({0.1, 0.4, 0.6, 0.9}));
}

}  // namespace
}  // namespace foresight
