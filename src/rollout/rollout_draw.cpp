// What a rollout draws before its first step (see rollout/rollout_draw.hpp).
#include "rollout/rollout_draw.hpp"

#include <algorithm>
#include <cmath>

#include "core/rng.hpp"

namespace foresight {
namespace {

constexpr double kMinGain = 0.05;

double gain(double sd, double n) { return sd > 0.0 ? std::max(kMinGain, 1.0 + sd * n) : 1.0; }

/// The whole degrees of freedom, drawn as squared normals of the side stream.
int whole_dof(const ProcessNoise& noise) {
  return noise.tail_dof > 0.0 ? int(std::floor(noise.tail_dof)) : 0;
}

}  // namespace

double gamma_below_one(double shape, Rng& rng) {
  const double d = shape + 1.0 - 1.0 / 3.0, c = 1.0 / std::sqrt(9.0 * d);
  double g = 0.0;
  for (;;) {
    const double x = rng.normal(), v = 1.0 + c * x;
    if (v <= 0.0) continue;
    const double v3 = v * v * v, u = rng.uniform01();
    if (u > 0.0 && std::log(u) < 0.5 * x * x + d - d * v3 + d * std::log(v3)) {
      g = d * v3;
      break;
    }
  }
  double u = rng.uniform01();
  while (u <= 0.0) u = rng.uniform01();
  return g * std::pow(u, 1.0 / shape);
}

RolloutDraw draw_rollout(const StartPose& start, const ProcessNoise& noise, std::uint64_t seed,
                         std::uint64_t stream) {
  RolloutDraw d;
  d.start = start.pose;
  const bool any = start.position_sd_m > 0.0 || start.heading_sd_rad > 0.0 ||
                   noise.wheel_gain_sd > 0.0 || noise.ir_gain_sd > 0.0;
  if (!any) return d;
  Rng rng(seed, stream + kSideStreamOffset);
  double n[5 + kIrSensorCount];
  for (double& v : n) v = rng.normal();
  if (noise.tail_dof > 0.0) {
    double chi2 = 0.0;
    const int whole = whole_dof(noise);
    for (int j = 0; j < whole; ++j) {
      const double z = rng.normal();
      chi2 += z * z;
    }
    const double fraction = noise.tail_dof - double(whole);
    if (fraction > 0.0) {
      Rng tail(seed, stream + kTailStreamOffset);
      chi2 += 2.0 * gamma_below_one(0.5 * fraction, tail);
    }
    const double scale = std::sqrt(noise.tail_dof / std::max(chi2, 1e-300));
    for (int i = 3; i < 5 + kIrSensorCount; ++i) n[i] *= scale;
  }
  if (start.position_sd_m > 0.0) {
    d.start.x_m += start.position_sd_m * n[0];
    d.start.y_m += start.position_sd_m * n[1];
  }
  if (start.heading_sd_rad > 0.0)
    d.start.theta_rad = wrap_angle(d.start.theta_rad + start.heading_sd_rad * n[2]);
  d.left_gain = gain(noise.wheel_gain_sd, n[3]);
  d.right_gain = gain(noise.wheel_gain_sd, n[4]);
  for (int i = 0; i < kIrSensorCount; ++i) d.ir_gain[i] = gain(noise.ir_gain_sd, n[5 + i]);
  return d;
}

WheelGainDrift::WheelGainDrift(const RolloutDraw&, const ProcessNoise& noise, std::uint64_t seed,
                               std::uint64_t stream) {
  if (!(noise.wheel_gain_time_s > 0.0) || !(noise.wheel_gain_sd > 0.0)) return;
  phi_ = std::exp(-kGainStepS / noise.wheel_gain_time_s);
  kick_ = noise.wheel_gain_sd * std::sqrt(1.0 - phi_ * phi_);
  every_ = std::llround(kGainStepS / kControlPeriodS);
  rng_ = Rng(seed, stream + kSideStreamOffset);
  // Past draw_rollout's draws.
  for (int i = 0; i < 5 + kIrSensorCount + whole_dof(noise); ++i) rng_.normal();
}

bool WheelGainDrift::advance(std::int64_t k, double& left_gain, double& right_gain) {
  if (phi_ >= 1.0 || k == 0 || k % every_ != 0) return false;
  left_gain = std::max(0.05, 1.0 + (left_gain - 1.0) * phi_ + kick_ * rng_.normal());
  right_gain = std::max(0.05, 1.0 + (right_gain - 1.0) * phi_ + kick_ * rng_.normal());
  return true;
}

}  // namespace foresight
