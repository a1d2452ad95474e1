#pragma once
/// \file How well a predicted distribution (the endpoints of N rollouts) explains one observed
/// position: its error, its Mahalanobis distance, its p-value, its log score and its energy
/// score. A prediction whose spread is right gives uniform p-values, covers the observations at
/// the nominal rates, and scores best in log and energy score.
///
/// The observation carries the tracking's noise, so the predicted observation is an endpoint
/// plus that noise: X_i = e_i + sigma n_i, n_i ~ N(0, I) (2-D, positions only), drawn from
/// `seed`. With m, S the mean and sample covariance of the endpoints e_i (S_obs = S + sigma^2 I):
///   error_m        |o - m|
///   mahalanobis    sqrt((o - m)^T S_obs^-1 (o - m))
///   log_score      log N(o; m, S_obs)                       (nats; higher is better)
///   energy_score_m mean_i |X_i - o| - mean_{i != j} |X_i - X_j| / 2   (metres; lower is better;
///                  the pairwise mean estimated beyond 2048 samples: mean_pairwise_distance_m)
///   p_value        P(a predicted observation is at least as far out as o): the rank of
///                  q_o = (o - mx)^T Sx^-1 (o - mx) among q_i, each X_i's squared Mahalanobis
///                  distance from the other N - 1 (mx, Sx the mean and covariance of the X_i), so
///                  that o and the X_i are measured alike:
///                      p = (1 + #{q_i >= q_o}) / (N + 1)            while q_o <= u,
///                      p = k / (N + 1) exp(-(q_o - u) / beta)       beyond,
///                  u the k-th largest q_i (k = max(5, N / 10)) and beta the mean excess of the
///                  larger ones over u: an exponential tail fitted to the k largest (exact for a
///                  Gaussian, whose squared distance is chi-square with 2 degrees of freedom), so
///                  that p reaches below 1 / (N + 1) in proportion to how far out o is.
/// The central 100 a % predicted region covers o when p_value >= 1 - a.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "foresight/core/pose.hpp"

namespace foresight {

/// The scores of one observation.
struct ForecastScore {
  double error_m = 0.0;
  double mahalanobis = 0.0;
  double p_value = 1.0;
  double log_score = 0.0;
  double energy_score_m = 0.0;
};

/// Scores `observed_m` against `endpoints` (at least 3) with tracking noise `observation_sd_m`
/// (> 0), the noise drawn from `seed`. Deterministic; no allocation beyond O(N).
ForecastScore score_forecast(const std::vector<Pose2>& endpoints,
                             const std::array<double, 2>& observed_m, double observation_sd_m,
                             std::uint64_t seed);

/// Up to this many predicted observations the energy score's pairwise term is exact: the mean
/// over all N (N - 1) / 2 pairs, O(N^2) (2048: 2.1 million distances; the goldens, tests and
/// benches use at most 1000 samples, the default is 100).
inline constexpr std::size_t kExactEnergyScoreSamples = 2048;
/// Beyond, the pairs the term is estimated from: about as many as the exact sum at
/// kExactEnergyScoreSamples, so a window's scoring time stops growing with N squared.
inline constexpr std::size_t kEnergyScorePairs =
    kExactEnergyScoreSamples * (kExactEnergyScoreSamples - 1) / 2;

/// mean_{i < j} |X_i - X_j| of the points (x_i, y_i) (metres; at least two). Exact up to
/// kExactEnergyScoreSamples points; beyond, the mean over the n L pairs (i, i + k mod n),
/// k = 1..L, L = ceil(kEnergyScorePairs / n) (< n / 2): every pair of independent draws has the
/// same expected distance, so this is an unbiased estimate of the same mean from n L of its
/// terms, O(kEnergyScorePairs + n) whatever n (a million rollouts: 3 lags).
double mean_pairwise_distance_m(const std::vector<double>& x, const std::vector<double>& y);

/// The p-value of squared distance `q_observed` among the `q` of N predicted observations, by
/// the rule above (q is reordered).
double tail_p_value(std::vector<double>& q, double q_observed);

/// Summaries over many scored observations.
struct ForecastSummary {
  int count = 0;
  std::array<double, 3>
      coverage{};  ///< shares with p_value >= 0.5, 0.1, 0.01: the 50/90/99 % regions
  double mean_log_score = 0.0;
  double mean_energy_score_m = 0.0;
  double mean_error_m = 0.0;
  double median_mahalanobis = 0.0;
  double max_mahalanobis = 0.0;
  /// How far the p-values are from uniform: T / n, T the Cramer-von Mises statistic
  ///   T = 1 / (12 n) + sum_i (p_(i) - (2 i - 1) / (2 n))^2
  /// over the sorted p-values p_(1) <= ... <= p_(n) (T is below 0.46 for 95 % of samples of a
  /// uniform distribution). T / n is the mean squared distance between the p-values' empirical
  /// distribution function and the uniform's, comparable across sets of windows of any size.
  double p_value_cramer_von_mises = 0.0;
};

/// The nominal probabilities of ForecastSummary::coverage.
inline constexpr std::array<double, 3> kCoverageLevels{0.5, 0.9, 0.99};

/// The summary of `scores` (zeros when empty).
ForecastSummary summarise_forecasts(const std::vector<ForecastScore>& scores);

}  // namespace foresight
