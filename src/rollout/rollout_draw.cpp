// What a rollout draws before its first step (see foresight/rollout/rollout_draw.hpp).
#include "foresight/rollout/rollout_draw.hpp"

#include <algorithm>

#include "foresight/core/rng.hpp"

namespace foresight {
namespace {

constexpr double kMinGain = 0.05;

double gain(double sd, double n) { return sd > 0.0 ? std::max(kMinGain, 1.0 + sd * n) : 1.0; }

}  // namespace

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

}  // namespace foresight
