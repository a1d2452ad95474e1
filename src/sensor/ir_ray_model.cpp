#include "foresight/sensor/ir_ray_model.hpp"

#include <algorithm>
#include <cmath>

#include "core/rng.hpp"
#include "foresight/core/error.hpp"
#include "foresight/sensor/ir_lookup.hpp"
#include "sensor/ir_ray_equation.hpp"

namespace foresight {

void IrRayModel::validate(const std::string& origin) const {
  const auto require = [&](bool ok, int i, const char* what) {
    if (!ok) throw InputError(origin + ": ir_ray sensor " + std::to_string(i) + ": " + what);
  };
  for (int i = 0; i < kIrSensorCount; ++i) {
    const IrRayParameters& p = sensors[i];
    require(std::isfinite(p.gain_counts) && p.gain_counts >= 0 && p.gain_counts <= 1e7, i,
            "gain_counts must be in [0, 1e7]");
    require(std::isfinite(p.offset_counts) && std::abs(p.offset_counts) <= kIrMaxReading, i,
            "offset_counts must be in [-4095, 4095]");
    require(p.falloff_distance_m > 0 && p.falloff_distance_m <= 1.0, i,
            "falloff_distance_m must be in (0, 1]");
    require(p.falloff_exponent >= 0 && p.falloff_exponent <= 20, i,
            "falloff_exponent must be in [0, 20]");
    require(p.falloff_shape >= 0.05 && p.falloff_shape <= 10, i,
            "falloff_shape must be in [0.05, 10]");
    require(p.angle_exponent >= 0 && p.angle_exponent <= 20, i,
            "angle_exponent must be in [0, 20]");
    require(p.angle_knee_exponent >= 0 && p.angle_knee_exponent <= 20, i,
            "angle_knee_exponent must be in [0, 20]");
    require(p.beam_sd_rad >= 0 && p.beam_sd_rad <= 1.0, i, "beam_sd_rad must be in [0, 1]");
    require(std::abs(p.mounting_error_rad) <= 0.5, i, "mounting_error_rad must be within +-0.5");
    require(p.noise_floor_counts >= 0 && p.noise_floor_counts <= 1000, i,
            "noise_floor_counts must be in [0, 1000]");
    require(p.noise_fraction >= 0 && p.noise_fraction <= 1, i, "noise_fraction must be in [0, 1]");
  }
  for (const auto& [name, rho] : reflectance)
    if (!(rho >= 0.0 && rho <= 10.0))
      throw InputError(origin + ": reflectance of '" + name + "' must be in [0, 10]");
  if (!(max_range_m > 0.0 && max_range_m <= 2.0))
    throw InputError(origin + ": ir_ray max_range_m must be in (0, 2]");
}

double IrRayModel::reflectance_of(const std::string& surface) const {
  const auto it = reflectance.find(surface);
  if (it == reflectance.end())
    throw InputError("surface '" + surface + "' has no reflectance in the calibration");
  return it->second;
}

RayFan make_ray_fan(const IrRayParameters& p, int rays) {
  RayFan fan;
  const int n = std::max(1, rays);
  double total = 0.0;
  for (int j = 0; j < n; ++j) {
    const double phi = n == 1 ? 0.0 : p.beam_sd_rad * (-2.0 + 4.0 * j / double(n - 1));
    const double w =
        p.beam_sd_rad > 0.0 ? std::exp(-phi * phi / (2.0 * p.beam_sd_rad * p.beam_sd_rad)) : 1.0;
    fan.angle_rad.push_back(phi + p.mounting_error_rad);
    fan.weight.push_back(w);
    total += w;
  }
  for (double& w : fan.weight) w /= total;
  fan.log_knee_m = std::log(p.falloff_distance_m);
  fan.exponent_over_shape = p.falloff_exponent / p.falloff_shape;
  return fan;
}

double mean_ray_reading(const IrRayParameters& p, const RayFan& fan, const RayHit* hits) {
  const ir_ray::SignalConstants constants{fan.log_knee_m, fan.exponent_over_shape, p.falloff_shape,
                                          p.angle_exponent, p.angle_knee_exponent};
  // Rays two at a time (one SSE2 register), the sum over the rays that hit in their order.
  double signal = 0.0;
  const std::size_t n = fan.weight.size();
  std::size_t j = 0;
  for (; j + 2 <= n; j += 2) {
    const RayHit &a = hits[j], &b = hits[j + 1];
    if (!a.hit && !b.hit) continue;
    const Lanes<2> s =
        ir_ray::lane_signal(Lanes<2>::of({a.distance_m, b.distance_m}),
                            Lanes<2>::of({a.cos_incidence, b.cos_incidence}), constants);
    if (a.hit) signal += fan.weight[j] * a.reflectance * s[0];
    if (b.hit) signal += fan.weight[j + 1] * b.reflectance * s[1];
  }
  if (j < n && hits[j].hit) {
    const Lanes<1> s = ir_ray::lane_signal(Lanes<1>(hits[j].distance_m),
                                           Lanes<1>(hits[j].cos_incidence), constants);
    signal += fan.weight[j] * hits[j].reflectance * s[0];
  }
  return p.offset_counts + p.gain_counts * signal;
}

double ray_reading_sd(const IrRayParameters& p, double mean_counts) {
  return p.noise_floor_counts + p.noise_fraction * std::max(0.0, mean_counts - p.offset_counts);
}

namespace {
// E[max(X - c, 0)] for X ~ N(mu, sd): m Phi(m / sd) + sd phi(m / sd) with m = mu - c.
double expected_excess(double m, double sd) {
  const double z = m / sd;
  return m * 0.5 * std::erfc(-z / std::sqrt(2.0)) +
         sd * std::exp(-0.5 * z * z) / std::sqrt(2.0 * M_PI);
}
}  // namespace

double expected_ray_reading(const IrRayParameters& p, double mean_counts) {
  const double sd = ray_reading_sd(p, mean_counts);
  if (!(sd > 0.0)) return std::clamp(mean_counts, 0.0, double(kIrMaxReading));
  return expected_excess(mean_counts, sd) - expected_excess(mean_counts - kIrMaxReading, sd);
}

int noisy_ray_reading(const IrRayParameters& p, double mean_counts, bool noise, Rng& rng) {
  double r = mean_counts;
  if (noise) r += ray_reading_sd(p, mean_counts) * rng.normal();
  if (!(r > 0.0)) return 0;
  return r >= kIrMaxReading ? kIrMaxReading : static_cast<int>(std::lround(r));
}

}  // namespace foresight
