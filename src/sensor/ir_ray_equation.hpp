#pragma once
// The per-ray signal of the ray IR model (the equation in foresight/sensor/ir_ray_model.hpp),
// written once as a template so that the simulators (double) and the calibration's automatic
// differentiation (ceres::Jet) evaluate exactly the same expression. Internal to the library.
#include <cmath>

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

}  // namespace foresight::ir_ray
