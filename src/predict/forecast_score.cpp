// Scoring a predicted distribution against an observation (see
// foresight/predict/forecast_score.hpp).
#include "foresight/predict/forecast_score.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "foresight/core/checks.hpp"
#include "foresight/core/error.hpp"
#include "foresight/core/rng.hpp"

namespace foresight {
namespace {

using Vec2 = std::array<double, 2>;

/// Mean and sample covariance (n - 1) of points given as separate coordinate arrays.
struct Moments {
  Vec2 mean{};
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  /// d^T S^-1 d for the offset d, with `add` added to the diagonal of S.
  double quadratic(double dx, double dy, double add) const {
    const double a = sxx + add, b = sxy, d = syy + add;
    const double det = a * d - b * b;
    if (!(det > 0.0)) return dx * dx + dy * dy > 0.0 ? INFINITY : 0.0;
    return std::max(0.0, (d * dx * dx - 2.0 * b * dx * dy + a * dy * dy) / det);
  }
};

Moments moments(const std::vector<double>& x, const std::vector<double>& y) {
  Moments m;
  const double n = double(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) m.mean[0] += x[i], m.mean[1] += y[i];
  m.mean[0] /= n;
  m.mean[1] /= n;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double dx = x[i] - m.mean[0], dy = y[i] - m.mean[1];
    m.sxx += dx * dx, m.sxy += dx * dy, m.syy += dy * dy;
  }
  m.sxx /= n - 1.0, m.sxy /= n - 1.0, m.syy /= n - 1.0;
  return m;
}

}  // namespace

double mean_pairwise_distance_m(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  double sum = 0.0;
  if (n <= kExactEnergyScoreSamples) {  // every pair, in this order (the bits of every run so far)
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) sum += std::hypot(x[i] - x[j], y[i] - y[j]);
    return sum / (double(n) * (double(n) - 1.0) / 2.0);
  }
  // Each point with the next `lags` ones around the circle: n * lags distinct pairs (lags < n / 2),
  // about as many as the exact sum takes at kExactEnergyScoreSamples, whatever n.
  const std::size_t lags = (kEnergyScorePairs + n - 1) / n;
  for (std::size_t k = 1; k <= lags; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = i + k < n ? i + k : i + k - n;
      sum += std::hypot(x[i] - x[j], y[i] - y[j]);
    }
  }
  return sum / (double(n) * double(lags));
}

double tail_p_value(std::vector<double>& q, double q_observed) {
  const std::size_t n = q.size();
  const std::size_t k = std::min(n, std::max<std::size_t>(5, n / 10));
  std::sort(q.begin(), q.end(), std::greater<double>());
  const double u = q[k - 1];
  if (!(q_observed > u)) {
    const std::size_t at_least = std::size_t(
        std::upper_bound(q.begin(), q.end(), q_observed, std::greater<double>()) - q.begin());
    // upper_bound with greater: the first q_i < q_observed; those before are >= it.
    return double(1 + at_least) / double(n + 1);
  }
  double excess = 0.0;
  for (std::size_t j = 0; j + 1 < k; ++j) excess += q[j] - u;
  const double beta = k > 1 ? excess / double(k - 1) : 0.0;
  // No spread among the largest: o lies beyond all of them by more than any scale they show.
  if (!(beta > 0.0)) return 0.0;
  return double(k) / double(n + 1) * std::exp(-(q_observed - u) / beta);
}

ForecastScore score_forecast(const std::vector<Pose2>& endpoints, const Vec2& o,
                             double observation_sd_m, std::uint64_t seed) {
  const std::size_t n = endpoints.size();
  if (n < 3) throw FieldError("samples", "must be at least 3 to score a prediction");
  if (!(observation_sd_m > 0.0) || !std::isfinite(observation_sd_m))
    throw FieldError("position_noise_m", "must be a finite number > 0");
  std::vector<double> ex(n), ey(n), x(n), y(n);
  Rng rng(seed, 0);
  for (std::size_t i = 0; i < n; ++i) {
    ex[i] = endpoints[i].x_m;
    ey[i] = endpoints[i].y_m;
    x[i] = ex[i] + observation_sd_m * rng.normal();
    y[i] = ey[i] + observation_sd_m * rng.normal();
  }
  ForecastScore s;
  const Moments e = moments(ex, ey);
  const double var = observation_sd_m * observation_sd_m;
  const double dx = o[0] - e.mean[0], dy = o[1] - e.mean[1];
  s.error_m = std::hypot(dx, dy);
  const double q_mean = e.quadratic(dx, dy, var);
  s.mahalanobis = std::sqrt(q_mean);
  const double det = (e.sxx + var) * (e.syy + var) - e.sxy * e.sxy;
  s.log_score = -std::log(2.0 * M_PI) - 0.5 * std::log(det) - 0.5 * q_mean;

  // The p-value: o's squared distance among the predicted observations', each of these from the
  // other N - 1 (closed form of leaving one out: Sherman-Morrison on the 2-by-2 covariance).
  const Moments m = moments(x, y);
  const double nn = double(n);
  const double c = nn / ((nn - 1.0) * (nn - 1.0));
  const double scale = (nn / (nn - 1.0)) * (nn / (nn - 1.0)) * (nn - 2.0) / (nn - 1.0);
  std::vector<double> q(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = m.quadratic(x[i] - m.mean[0], y[i] - m.mean[1], 0.0);
    const double left = 1.0 - c * a;
    q[i] = left > 1e-12 ? scale * a / left : INFINITY;
  }
  s.p_value = tail_p_value(q, m.quadratic(o[0] - m.mean[0], o[1] - m.mean[1], 0.0));

  double to_o = 0.0;
  for (std::size_t i = 0; i < n; ++i) to_o += std::hypot(x[i] - o[0], y[i] - o[1]);
  s.energy_score_m = to_o / nn - 0.5 * mean_pairwise_distance_m(x, y);
  return s;
}

ForecastSummary summarise_forecasts(const std::vector<ForecastScore>& scores) {
  ForecastSummary s;
  s.count = int(scores.size());
  if (scores.empty()) return s;
  std::vector<double> m, p;
  for (const ForecastScore& f : scores) {
    p.push_back(f.p_value);
    for (std::size_t k = 0; k < kCoverageLevels.size(); ++k)
      s.coverage[k] += f.p_value >= 1.0 - kCoverageLevels[k] ? 1.0 : 0.0;
    s.mean_log_score += f.log_score;
    s.mean_energy_score_m += f.energy_score_m;
    s.mean_error_m += f.error_m;
    m.push_back(f.mahalanobis);
  }
  const double n = double(scores.size());
  for (double& c : s.coverage) c /= n;
  s.mean_log_score /= n;
  s.mean_energy_score_m /= n;
  s.mean_error_m /= n;
  std::sort(p.begin(), p.end());
  double w2 = 1.0 / (12.0 * n);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double d = p[i] - (2.0 * double(i) + 1.0) / (2.0 * n);
    w2 += d * d;
  }
  s.p_value_cramer_von_mises = w2 / n;
  std::sort(m.begin(), m.end());
  s.median_mahalanobis =
      m.size() % 2 ? m[m.size() / 2] : 0.5 * (m[m.size() / 2 - 1] + m[m.size() / 2]);
  s.max_mahalanobis = m.back();
  return s;
}

}  // namespace foresight
