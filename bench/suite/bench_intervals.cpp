// Intervals across seeds (see suite/bench_intervals.hpp).
#include "suite/bench_intervals.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "foresight/core/error.hpp"

namespace foresight {

double student_t_central_probability(double t, int dof) {
  if (dof < 1) throw FieldError("dof", "must be at least 1");
  if (!(t > 0.0)) return 0.0;
  if (std::isinf(t)) return 1.0;
  const double theta = std::atan(t / std::sqrt(double(dof)));
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  double sum = 0.0;
  if (dof % 2 == 0) {
    // sin(theta) (1 + 1/2 c^2 + 1*3/(2*4) c^4 + ... + 1*3*..*(dof-3)/(2*4*..*(dof-2)) c^(dof-2))
    double term = 1.0;
    sum = term;
    for (int k = 1; k <= (dof - 2) / 2; ++k) {
      term *= c * c * double(2 * k - 1) / double(2 * k);
      sum += term;
    }
    return s * sum;
  }
  // 2/pi (theta + sin(theta) (c + 2/3 c^3 + ... + 2*4*..*(dof-3)/(3*5*..*(dof-2)) c^(dof-2)))
  if (dof > 1) {
    double term = c;
    sum = term;
    for (int k = 1; k <= (dof - 3) / 2; ++k) {
      term *= c * c * double(2 * k) / double(2 * k + 1);
      sum += term;
    }
  }
  return 2.0 / M_PI * (theta + s * sum);
}

double student_t_central_quantile(double probability, int dof) {
  if (!(probability >= 0.0 && probability < 1.0))
    throw FieldError("probability", "must be in [0, 1)");
  double lo = 0.0, hi = 1.0;
  while (student_t_central_probability(hi, dof) < probability) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 0.0; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (student_t_central_probability(mid, dof) < probability ? lo : hi) = mid;
  }
  return hi;
}

SeedInterval seed_interval(const std::vector<double>& per_seed, ValueRange range) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  SeedInterval r{kNaN, kNaN, kNaN, 0};
  double sum = 0.0;
  for (double v : per_seed)
    if (std::isfinite(v)) {
      sum += v;
      ++r.seeds;
    }
  if (r.seeds == 0) return r;
  r.mean = sum / double(r.seeds);
  if (r.seeds < 2) return r;
  double squares = 0.0;
  for (double v : per_seed)
    if (std::isfinite(v)) squares += (v - r.mean) * (v - r.mean);
  const double sd = std::sqrt(squares / double(r.seeds - 1));
  const double half =
      student_t_central_quantile(0.95, r.seeds - 1) * sd / std::sqrt(double(r.seeds));
  r.low = std::max(range.low, r.mean - half);
  r.high = std::min(range.high, r.mean + half);
  return r;
}

}  // namespace foresight
