// What a rollout draws before its first step (rollout_draw.hpp): Student-t gains of any real
// degrees of freedom follow that distribution, and a fractional part moves no other draw.
#include "rollout/rollout_draw.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace foresight {
namespace {

/// Student's t distribution function with `dof` degrees of freedom (>= 1), by Simpson's rule
/// over theta = atan(t), where the density times sec^2 is smooth.
double student_t_cdf(double x, double dof) {
  const double c =
      std::exp(std::lgamma(0.5 * (dof + 1.0)) - std::lgamma(0.5 * dof)) / std::sqrt(dof * M_PI);
  const auto f = [&](double th) {
    const double t = std::tan(th), sec = 1.0 / std::cos(th);
    return c * std::pow(1.0 + t * t / dof, -0.5 * (dof + 1.0)) * sec * sec;
  };
  const int n = 2000;
  const double b = std::atan(std::fabs(x)), h = b / n;
  double s = f(0.0) + f(b);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(i * h);
  return 0.5 + std::copysign(s * h / 3.0, x);
}

/// The left wheel's standardised deviation (gain - 1) / sd of `count` rollouts.
std::vector<double> left_deviations(const ProcessNoise& noise, int count) {
  std::vector<double> out;
  out.reserve(std::size_t(count));
  const StartPose start{{0.0, 0.0, 0.0}, 0.0, 0.0};
  for (int s = 0; s < count; ++s)
    out.push_back((draw_rollout(start, noise, 7, std::uint64_t(s)).left_gain - 1.0) /
                  noise.wheel_gain_sd);
  return out;
}

// The largest gap between the deviations' empirical distribution and Student's t on a grid
// over [-10, 10]: at 20 000 draws, below 0.014 (the 0.1 % critical value of the
// Kolmogorov-Smirnov distance is 0.0138), while t with 1 or 2 degrees of freedom is 0.036 and
// 0.020 away from t with 1.5.
TEST(RolloutDraw, StudentTGainsOfFractionalDegreesFollowTheirDistribution) {
  for (const double dof : {1.5, 2.5}) {
    ProcessNoise noise;
    noise.wheel_gain_sd = 1e-6;  // far from the gains' floor of 0.05
    noise.tail_dof = dof;
    std::vector<double> d = left_deviations(noise, 20000);
    std::sort(d.begin(), d.end());
    double gap = 0.0;
    for (double x = -10.0; x <= 10.0; x += 0.1) {
      const double below = double(std::upper_bound(d.begin(), d.end(), x) - d.begin());
      gap = std::max(gap, std::fabs(below / double(d.size()) - student_t_cdf(x, dof)));
    }
    EXPECT_LT(gap, 0.014) << dof;
  }
}

// The fraction's Gamma variate comes from the tail stream: the side stream's normals are those
// of the whole degrees, so each rollout's two wheel deviations keep their ratio, and only the
// common scale changes.
TEST(RolloutDraw, AFractionalDegreeMovesNoOtherDraw) {
  ProcessNoise whole, fractional;
  whole.wheel_gain_sd = fractional.wheel_gain_sd = 1e-4;
  whole.tail_dof = 1.0;
  fractional.tail_dof = 1.75;
  const StartPose start{{0.1, 0.2, 0.3}, 0.001, 0.01};
  int scaled = 0;
  for (std::uint64_t s = 0; s < 200; ++s) {
    const RolloutDraw a = draw_rollout(start, whole, 3, s),
                      b = draw_rollout(start, fractional, 3, s);
    EXPECT_EQ(a.start.x_m, b.start.x_m);
    EXPECT_EQ(a.start.theta_rad, b.start.theta_rad);
    const double ra = (a.left_gain - 1.0) / (a.right_gain - 1.0);
    const double rb = (b.left_gain - 1.0) / (b.right_gain - 1.0);
    EXPECT_NEAR(ra, rb, 1e-6 * std::fabs(ra) + 1e-9) << s;
    scaled += a.left_gain != b.left_gain ? 1 : 0;
  }
  EXPECT_EQ(scaled, 200);
}

// Gamma(a) has mean a and variance a: over 20 000 draws of a = 0.25 the mean is within 0.015
// (four standard errors) and the variance within 0.03.
TEST(RolloutDraw, GammaBelowOneHasItsMeanAndVariance) {
  Rng rng(11, 0);
  const double a = 0.25;
  const int n = 20000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double g = gamma_below_one(a, rng);
    ASSERT_GE(g, 0.0);
    sum += g, sum2 += g * g;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, a, 0.015);
  EXPECT_NEAR(var, a, 0.03);
}

}  // namespace
}  // namespace foresight
