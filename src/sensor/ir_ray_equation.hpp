#pragma once
// The per-ray signal of the ray IR model (the equation in foresight/sensor/ir_ray_model.hpp):
// `signal`, a template that the calibration evaluates with doubles and with its automatic
// differentiation's ceres::Jet, using the standard library's logarithms and exponentials; and
// `lane_signal`, the same expression step for step on N rays at once with core/fast_math.hpp's,
// which the simulators evaluate (the two agree within 1e-12 of the signal:
// tests/core/fast_math_test.cpp). Internal to the library.
#include <cmath>

#include "core/fast_math.hpp"
#include "core/lanes.hpp"

namespace foresight::ir_ray {

/// Smallest cosine of incidence used: a grazing hit keeps finite derivatives.
inline constexpr double kMinCosIncidence = 1e-9;

/// S / rho = cos^k (1 + (d / (c cos^m))^n)^(-p/n) for one ray hitting at `distance_m` with
/// cosine of incidence `cos_incidence` (> 0); log c = `log_knee_m` (the fit's own parameter,
/// and one logarithm a sensor for the simulators), p = `exponent`, n = `shape`,
/// k = `angle_exponent`, m = `knee_angle_exponent`. Written with logarithms, as
///   exp(k log cos - (p / n) log1p(exp(n (log d - log c - m log cos)))),
/// five logarithms and exponentials and a few multiplies a ray, none of them a power (which is a
/// logarithm and an exponential inside, with the care of a general x^y: the direct form takes
/// two powers, a logarithm and two exponentials).
template <class T>
T signal(const T& distance_m, const T& cos_incidence, const T& log_knee_m, const T& exponent,
         const T& shape, const T& angle_exponent, const T& knee_angle_exponent) {
  using std::exp;
  using std::log;
  using std::log1p;
  const T log_cos = log(cos_incidence < T(kMinCosIncidence) ? T(kMinCosIncidence) : cos_incidence);
  const T bend = distance_m > T(0)
                     ? exp(shape * (log(distance_m) - log_knee_m - knee_angle_exponent * log_cos))
                     : T(0);
  return exp(angle_exponent * log_cos - exponent / shape * log1p(bend));
}

/// One sensor's constants of `lane_signal`.
struct SignalConstants {
  double log_knee_m;           ///< log c
  double exponent_over_shape;  ///< p / n
  double shape;                ///< n
  double angle_exponent;       ///< k
  double knee_angle_exponent;  ///< m
};

/// `signal` on N rays at once, with the fast logarithm and exponential; a ray at distance 0
/// reads the flat part of the falloff, as there. Every lane is computed (no branch); a lane's
/// bits do not depend on N.
template <int N>
Lanes<N> lane_signal(Lanes<N> distance_m, Lanes<N> cos_incidence, const SignalConstants& c) {
  using L = Lanes<N>;
  const L min_cos(kMinCosIncidence);
  const L log_cos = fast::log(select(cos_incidence < min_cos, min_cos, cos_incidence));
  const typename L::Mask at_distance = distance_m > L(0.0);
  const L log_distance = fast::log(select(at_distance, distance_m, L(1.0)));
  const L bend = fast::log1p_exp(
      L(c.shape) * ((log_distance - L(c.log_knee_m)) - L(c.knee_angle_exponent) * log_cos));
  const L softplus = select(at_distance, bend, L(0.0));
  return fast::exp(L(c.angle_exponent) * log_cos - L(c.exponent_over_shape) * softplus);
}

}  // namespace foresight::ir_ray
