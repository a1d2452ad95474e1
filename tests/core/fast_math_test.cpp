// The lane logarithm and exponential (core/fast_math.hpp) against the standard library's, a
// lane's bits alone and beside another, and the ray IR signal the simulators evaluate with them
// against the one the calibration fits.
#include "core/fast_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/rng.hpp"
#include "sensor/ir_ray_equation.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

// The lane functions on one lane.
double fast_exp(double x) { return fast::exp(Lanes<1>(x))[0]; }
double fast_log(double x) { return fast::log(Lanes<1>(x))[0]; }
double fast_log1p_exp(double z) { return fast::log1p_exp(Lanes<1>(z))[0]; }

// Distance in units in the last place between two finite doubles of the same sign.
double ulps(double a, double b) {
  if (a == b) return 0.0;
  return std::abs(a - b) / (std::nextafter(std::abs(b), INFINITY) - std::abs(b));
}

TEST(FastMath, ExpIsWithinFourUlpsOfTheStandardOne) {
  Rng rng(3, 0);
  double worst = 0.0;
  for (int k = 0; k < 400000; ++k) {
    // Wide arguments, and the narrow ones the ray model mostly takes.
    const double x = k % 2 == 0 ? rng.uniform_symmetric(708.0) : rng.uniform_symmetric(30.0);
    worst = std::max(worst, ulps(fast_exp(x), std::exp(x)));
  }
  EXPECT_LE(worst, 4.0);
  for (double x : {0.0, -0.0, 1.0, -1.0, 0.5 * std::log(2.0), -0.5 * std::log(2.0), 708.0, 709.0,
                   -708.0, 1e-300, -1e-300})
    EXPECT_LE(ulps(fast_exp(x), std::exp(x)), 4.0) << x;
  EXPECT_EQ(fast_exp(0.0), 1.0);
  // Beyond the domain: zero below it, e^709 above it, never a wrapped exponent.
  EXPECT_EQ(fast_exp(-708.5), 0.0);
  EXPECT_EQ(fast_exp(-1e6), 0.0);
  EXPECT_EQ(fast_exp(-std::numeric_limits<double>::infinity()), 0.0);
  EXPECT_EQ(fast_exp(1e6), fast_exp(709.0));
  EXPECT_TRUE(std::isfinite(fast_exp(std::numeric_limits<double>::infinity())));
}

TEST(FastMath, LogIsWithinFourUlpsOfTheStandardOneInAbsoluteTerms) {
  Rng rng(4, 0);
  double worst = 0.0;
  for (int k = 0; k < 400000; ++k) {
    // Mantissas on both sides of sqrt(2) and exponents over the whole normal range, and values
    // near 1 where ln x is small (its error is bounded relative to 1 there).
    const double x = k % 2 == 0
                         ? std::ldexp(1.0 + rng.uniform01(), int(rng.uniform_symmetric(1020.0)))
                         : 1.0 + rng.uniform_symmetric(0.3);
    const double exact = std::log(x);
    const double scale = std::max(1.0, std::abs(exact));
    worst = std::max(worst, std::abs(fast_log(x) - exact) / (scale * 0x1p-52));
  }
  EXPECT_LE(worst, 4.0);
  EXPECT_EQ(fast_log(1.0), 0.0);
  EXPECT_EQ(fast_log(2.0), std::log(2.0));
  for (double x : {std::sqrt(2.0), std::nextafter(std::sqrt(2.0), 0.0),
                   std::nextafter(std::sqrt(2.0), 2.0), std::sqrt(0.5), 1e-9, 0.12, 1e300,
                   std::numeric_limits<double>::min(), std::numeric_limits<double>::max()})
    EXPECT_LE(std::abs(fast_log(x) - std::log(x)),
              4 * std::max(1.0, std::abs(std::log(x))) * 0x1p-52)
        << x;
  // Zero and subnormals are taken as the smallest normal number: finite, never NaN.
  EXPECT_EQ(fast_log(0.0), std::log(std::numeric_limits<double>::min()));
  EXPECT_EQ(fast_log(5e-324), std::log(std::numeric_limits<double>::min()));
}

TEST(FastMath, SoftplusFollowsLog1pOfExpWithoutOverflow) {
  for (double z = -800.0; z <= 800.0; z += 0.37) {
    const double exact = z > 30.0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z));
    EXPECT_LE(std::abs(fast_log1p_exp(z) - exact), 8 * std::max(1.0, std::abs(exact)) * 0x1p-52)
        << z;
  }
  EXPECT_EQ(fast_log1p_exp(1e6), 1e6);
  EXPECT_EQ(fast_log1p_exp(-1e6), 0.0);
}

TEST(FastMath, TwoLanesHaveTheBitsOfEachLaneAlone) {
  Rng rng(6, 0);
  for (int k = 0; k < 20000; ++k) {
    const double x[2] = {rng.uniform_symmetric(700.0), rng.uniform_symmetric(5.0)};
    const double y[2] = {std::ldexp(rng.uniform01() + 0.5, int(rng.uniform_symmetric(1000.0))),
                         k % 3 == 0 ? 1e-320 : rng.uniform01()};
    const Lanes<2> e = fast::exp(Lanes<2>::of(x)), l = fast::log(Lanes<2>::of(y));
    const Lanes<2> s = fast::log1p_exp(Lanes<2>::of(x));
    for (int r = 0; r < 2; ++r) {
      EXPECT_EQ(test::double_bits(e[r]), test::double_bits(fast_exp(x[r])));
      EXPECT_EQ(test::double_bits(l[r]), test::double_bits(fast_log(y[r])));
      EXPECT_EQ(test::double_bits(s[r]), test::double_bits(fast_log1p_exp(x[r])));
    }
  }
}

// The simulators' signal (lane_signal) against the calibration's (signal, the standard
// library's functions) over the shipped calibration's parameter ranges and wider, distances out
// past the rays' range and incidences to grazing: relative differences below 1e-12 (the
// exponent's own rounding, up to a few hundred at grazing incidence, sets them), far below a
// count of a reading; and two rays at once have the bits of each alone.
TEST(FastMath, TheSimulatorsRaySignalIsTheCalibrationsToRounding) {
  Rng rng(5, 0);
  double worst = 0.0;
  for (int k = 0; k < 100000; ++k) {
    const double c = std::exp(-6.0 * rng.uniform01() - 2.0);  // knees 0.3 to 135 mm
    const double p = 8.0 * rng.uniform01(), n = 0.2 + 2.0 * rng.uniform01();
    const double ka = 2.0 * rng.uniform01(), m = 2.0 * rng.uniform01();
    const ir_ray::SignalConstants constants{std::log(c), p / n, n, ka, m};
    double d[2], cos_incidence[2];
    for (int r = 0; r < 2; ++r) {
      d[r] = k % 17 == 0 && r == 1 ? 0.0 : 1e-4 + 0.2 * rng.uniform01();
      cos_incidence[r] = k % 10 == 0 ? 1e-10 : rng.uniform01();
    }
    const Lanes<2> pair =
        ir_ray::lane_signal(Lanes<2>::of(d), Lanes<2>::of(cos_incidence), constants);
    for (int r = 0; r < 2; ++r) {
      const double alone =
          ir_ray::lane_signal(Lanes<1>(d[r]), Lanes<1>(cos_incidence[r]), constants)[0];
      EXPECT_EQ(test::double_bits(pair[r]), test::double_bits(alone));
      const double exact = ir_ray::signal(d[r], cos_incidence[r], std::log(c), p, n, ka, m);
      if (exact < 1e-300) {
        EXPECT_LT(alone, 1e-290);
        continue;
      }
      worst = std::max(worst, std::abs(alone - exact) / exact);
    }
  }
  EXPECT_LT(worst, 1e-12);
  // At distance 0: the flat part of the falloff, the angle term alone.
  const ir_ray::SignalConstants flat{std::log(0.01), 8.0, 0.5, 1.0, 1.0};
  EXPECT_EQ((ir_ray::lane_signal(Lanes<1>(0.0), Lanes<1>(1.0), flat)[0]), 1.0);
}

}  // namespace
}  // namespace foresight
