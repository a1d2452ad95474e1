#pragma once
/// \file How much a measurement of the suite moves with the seed: the mean of one value measured
/// with each of several seeds, and the 95 % Student-t interval of that mean,
///     mean +- t(0.975, n - 1) s / sqrt(n)
/// (n the seeds with a finite value, s their sample standard deviation), clipped to the range the
/// value can take (an AUC or a share to [0, 1], an error to [0, inf)). The seeds' values are
/// independent Monte Carlo estimates of the same quantity, so the interval says how far the mean
/// may be from what infinitely many seeds would give; with one seed it is undefined.
#include <cmath>
#include <vector>

namespace foresight {

/// The method of every interval in a bench report, as the reports name it.
inline constexpr const char* kSeedIntervalMethod =
    "95 % Student-t interval of the mean across seeds (mean +- t(0.975, n-1) s/sqrt(n), clipped "
    "to the value's range)";

/// A value's mean over seeds and its 95 % interval (NaN where undefined).
struct SeedInterval {
  double mean;  ///< NaN when no seed gave a finite value
  double low;   ///< NaN with fewer than 2 finite values
  double high;  ///< NaN with fewer than 2 finite values
  int seeds;    ///< seeds with a finite value
};

/// P(|T| <= t) for T Student-t distributed with `dof` >= 1 degrees of freedom and t >= 0
/// (Abramowitz and Stegun 26.7.3 and 26.7.4, exact for whole degrees of freedom).
double student_t_central_probability(double t, int dof);

/// The t >= 0 with P(|T| <= t) = `probability` (in [0, 1)) for `dof` >= 1 degrees of freedom:
/// t(0.975, dof) for probability 0.95. Found by bisection to double precision.
double student_t_central_quantile(double probability, int dof);

/// The range a value can take, for clipping its interval.
struct ValueRange {
  double low = -INFINITY;
  double high = INFINITY;
};
inline constexpr ValueRange kAnyValue{};
inline constexpr ValueRange kShare{0.0, 1.0};             ///< AUC, TPR, coverage
inline constexpr ValueRange kNonNegative{0.0, INFINITY};  ///< errors, energy scores

/// The mean of the finite values of `per_seed` (in their order, so the same values give the same
/// bits) and its 95 % Student-t interval clipped to `range`: low == high == mean when the values
/// are all equal.
SeedInterval seed_interval(const std::vector<double>& per_seed, ValueRange range = kAnyValue);

}  // namespace foresight
