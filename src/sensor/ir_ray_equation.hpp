#pragma once
// The per-ray signal of the ray IR model (the equation in foresight/sensor/ir_ray_model.hpp), written
// once as a template so that the simulators (double) and the calibration's automatic
// differentiation (ceres::Jet) evaluate exactly the same expression. Internal to the library.
#include <cmath>

namespace foresight::ir_ray {

/// Smallest cosine of incidence used: a grazing hit keeps finite derivatives.
inline constexpr double kMinCosIncidence = 1e-9;

/// S / rho = cos^k (1 + (d / (c cos^m))^n)^(-p / n) for one ray hitting at `distance_m` with
/// cosine of incidence `cos_incidence` (> 0); c = `knee_m`, p = `exponent`, n = `shape`,
/// k = `angle_exponent`, m = `knee_angle_exponent`.
template <class T>
T signal(const T& distance_m, const T& cos_incidence, const T& knee_m, const T& exponent,
         const T& shape, const T& angle_exponent, const T& knee_angle_exponent) {
  using std::exp;
  using std::log;
  using std::pow;
  const T log_cos = log(cos_incidence < T(kMinCosIncidence) ? T(kMinCosIncidence) : cos_incidence);
  const T knee = knee_m * exp(knee_angle_exponent * log_cos);
  const T ratio = distance_m / knee;
  const T bend = ratio > T(0) ? pow(ratio, shape) : T(0);
  return exp(angle_exponent * log_cos) * pow(T(1) + bend, -exponent / shape);
}

}  // namespace foresight::ir_ray
