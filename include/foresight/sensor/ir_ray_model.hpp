#pragma once
/// \file The angle- and reflectance-aware IR response of the `raycast` and `dynamic` fidelities.
///
/// Each sensor i casts a cone of N rays. Ray j leaves the sensor at angle
///     phi_j = -2 s_i + 4 s_i j / (N - 1)   (phi_0 = 0 when N = 1)
/// from the sensor's true axis, which is its nominal (URDF) heading turned by the mounting error
/// delta_i; s_i is the beam's angular standard deviation. Ray j carries the Gaussian weight
///     w_j = exp(-phi_j^2 / (2 s_i^2)) / sum_k exp(-phi_k^2 / (2 s_i^2)).
/// A ray that hits a surface at distance d_j (metres, from the sensor), with incidence angle
/// alpha_j (between the reversed ray and the surface normal) on a material of reflectance rho_j
/// (relative to the white arena wall, rho = 1), returns the signal
///     S_j = rho_j * cos(alpha_j)^k_i * (1 + (d_j / (c_i cos(alpha_j)^m_i))^n_i)^(-p_i / n_i)
/// (Lambert-like angle term with exponent k_i; a distance falloff that is flat well inside the
/// knee c_i and falls as d^-p_i well beyond it, n_i setting how gradual the bend is; an oblique
/// ray's knee shrinks as cos(alpha)^m_i, so that tilting the surface costs little close up and
/// cos^(k + m p) far away, as the recorded sweeps show). n = 1, m = 0 give the plain
/// (1 + d / c)^-p. A ray that hits nothing within range returns 0. The mean reading is
///     R = offset_i + gain_i * sum_j w_j S_j,
/// and the reading is R plus Gaussian noise of standard deviation
///     sigma = noise_floor_i + noise_fraction_i * (R - offset_i),
/// rounded to an integer count and clamped to [0, 4095] (the ADC saturates). The expected
/// value of that clamped reading (what a sweep's cell mean estimates) is, for X ~ N(R, sigma),
///     E[clamp(X, 0, M)] = g(R) - g(R - M),  g(m) = m Phi(m / sigma) + sigma phi(m / sigma),
/// with M = 4095 and Phi, phi the standard normal distribution and density (rounding to whole
/// counts leaves the mean unchanged to well below a count).
/// All parameters are calibration data (calibration/*.yaml, `ir_ray` section).
#include <array>
#include <map>
#include <string>
#include <vector>

#include "foresight/core/robot_io.hpp"
#include "foresight/export.hpp"

namespace foresight {

class Rng;

/// One sensor's parameters of the ray model.
struct IrRayParameters {
  double gain_counts = 4000.0;        ///< signal at zero distance, face-on, white wall
  double offset_counts = 60.0;        ///< reading with nothing in range (ambient, bias)
  double falloff_distance_m = 0.008;  ///< c: knee of the distance falloff
  double falloff_exponent = 3.0;      ///< p
  double falloff_shape = 1.0;         ///< n: sharpness of the knee (> 0)
  double angle_exponent = 1.0;        ///< k: 1 is Lambertian; 0 ignores the incidence angle
  double angle_knee_exponent = 0.0;   ///< m: how the knee shrinks with incidence; 0: it does not
  double beam_sd_rad = 0.2;           ///< s: angular standard deviation of the beam
  double mounting_error_rad = 0.0;    ///< delta: true axis minus nominal heading (CCW +)
  double noise_floor_counts = 4.0;    ///< noise SD with no signal
  double noise_fraction = 0.025;      ///< noise SD per count of signal
};

/// One parameter of IrRayParameters and its key in calibration files.
struct IrRayField {
  const char* key;
  double IrRayParameters::*member;
};

/// Every parameter, in the order of the calibration file (and of the fit's mean parameters,
/// which are the first nine).
inline constexpr IrRayField kIrRayFields[] = {
    {"gain_counts", &IrRayParameters::gain_counts},
    {"offset_counts", &IrRayParameters::offset_counts},
    {"falloff_distance_m", &IrRayParameters::falloff_distance_m},
    {"falloff_exponent", &IrRayParameters::falloff_exponent},
    {"falloff_shape", &IrRayParameters::falloff_shape},
    {"angle_exponent", &IrRayParameters::angle_exponent},
    {"angle_knee_exponent", &IrRayParameters::angle_knee_exponent},
    {"beam_sd_rad", &IrRayParameters::beam_sd_rad},
    {"mounting_error_rad", &IrRayParameters::mounting_error_rad},
    {"noise_floor_counts", &IrRayParameters::noise_floor_counts},
    {"noise_fraction", &IrRayParameters::noise_fraction},
};

/// What one ray saw.
struct RayHit {
  bool hit = false;            ///< false: nothing within range
  double distance_m = 0.0;     ///< from the sensor to the hit point
  double cos_incidence = 1.0;  ///< cos(alpha), in [0, 1]
  double reflectance = 1.0;    ///< of the surface hit, relative to the white wall
};

/// The ray model of all sensors, with the reflectance of every known surface.
struct FORESIGHT_API IrRayModel {
  std::array<IrRayParameters, kIrSensorCount> sensors{};
  std::map<std::string, double> reflectance{{"arena_wall", 1.0}};
  double max_range_m = 0.12;  ///< rays are cast this far; beyond it a ray sees nothing

  /// Throws InputError (prefixed by `origin`) unless every parameter is finite and in range.
  void validate(const std::string& origin) const;
  /// The reflectance of `surface`; throws InputError naming it when it has none.
  double reflectance_of(const std::string& surface) const;
};

/// The directions and weights of one sensor's rays for a given ray count, and the constants of
/// its signal that are not parameters themselves: computed once per scene, not per step.
struct RayFan {
  std::vector<double> angle_rad;     ///< phi_j + delta_i: relative to the nominal heading
  std::vector<double> weight;        ///< w_j, summing to 1
  double log_knee_m = 0.0;           ///< log c of the sensor it was made for
  double exponent_over_shape = 0.0;  ///< p / n of that sensor
};

/// The fan of sensor parameters `p` with `rays` rays (>= 1).
FORESIGHT_API RayFan make_ray_fan(const IrRayParameters& p, int rays);

/// Mean reading R (counts, not clamped) for the hits of one fan; no allocation. The simulators'
/// evaluation of the signal: with the fast logarithm and exponential (core/fast_math.hpp),
/// within 1e-12 (relative) of the standard library's that the calibration fits with.
FORESIGHT_API double mean_ray_reading(const IrRayParameters& p, const RayFan& fan,
                                      const RayHit* hits);

/// The noisy integer reading for mean `mean_counts`: adds Gaussian noise (when `noise`),
/// rounds and clamps to [0, 4095].
FORESIGHT_API int noisy_ray_reading(const IrRayParameters& p, double mean_counts, bool noise,
                                    Rng& rng);

/// Noise standard deviation (counts) of a reading whose mean is `mean_counts`:
/// noise_floor + noise_fraction * max(0, mean - offset).
FORESIGHT_API double ray_reading_sd(const IrRayParameters& p, double mean_counts);

/// Expected value (counts) of noisy_ray_reading(p, mean_counts, true, .): the mean of the
/// clamped Gaussian reading (see the equation above); equals clamp(mean, 0, 4095) without noise.
FORESIGHT_API double expected_ray_reading(const IrRayParameters& p, double mean_counts);

}  // namespace foresight
