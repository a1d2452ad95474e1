#pragma once
/// \file What a rollout draws once, before its first step: its start (StartPose), its wheels'
/// gains and its IR sensors' gains (the fidelity's ProcessNoise). Drawn from a side stream of
/// the rollout (stream s + 2^63 of the seed), so the noise the rollout draws step by step (its
/// stream s) is the same whatever is drawn here, and a rollout with no start uncertainty and
/// no process noise has exactly the bits it has without them.
#include <array>
#include <cstdint>

#include "core/rng.hpp"
#include "foresight/core/pose.hpp"
#include "foresight/core/robot_io.hpp"
#include "foresight/model/calibration.hpp"
#include "foresight/rollout/simulator.hpp"

namespace foresight {

/// One rollout's draws.
struct RolloutDraw {
  Pose2 start;              ///< x + sd n_x, y + sd n_y, theta + heading_sd n_theta (wrapped)
  double left_gain = 1.0;   ///< 1 + g_left
  double right_gain = 1.0;  ///< 1 + g_right
  std::array<double, kIrSensorCount> ir_gain{1, 1, 1, 1, 1, 1, 1, 1};  ///< 1 + e_i
};

/// The draws of rollout `stream` of `seed`: 13 standard normals of its side stream, in the
/// order x, y, theta, left, right, IR0..IR7, whichever of them are used. A gain is not allowed
/// below 0.05 (a wheel or sensor that the noise would reverse).
/// With Student-t gains (ProcessNoise::tail_dof k > 0), chi2_k is the sum of the squares of the
/// next floor(k) normals of the side stream, plus, for a fractional part f = k - floor(k) > 0,
/// 2 Gamma(f / 2) drawn from the rollout's tail stream (kTailStreamOffset), whose rejection
/// sampling uses as many draws as it needs without moving the side stream.
RolloutDraw draw_rollout(const StartPose& start, const ProcessNoise& noise, std::uint64_t seed,
                         std::uint64_t stream);

/// A rollout's wheel gains as they drift (ProcessNoise::wheel_gain_time_s > 0): every
/// kGainStepS the gain g of each wheel takes an Ornstein-Uhlenbeck step about 1,
///   g <- 1 + (g - 1) phi + wheel_gain_sd sqrt(1 - phi^2) n,   phi = exp(-kGainStepS / time),
/// from its drawn value, with normals from the rollout's side stream after the draws of
/// draw_rollout. With a time of 0 the gains stay as drawn.
class WheelGainDrift {
 public:
  /// Time between two steps of the gains.
  static constexpr double kGainStepS = 0.1;
  WheelGainDrift() = default;  ///< no drift
  WheelGainDrift(const RolloutDraw& draw, const ProcessNoise& noise, std::uint64_t seed,
                 std::uint64_t stream);
  /// Whether the gains drift.
  bool drifting() const { return phi_ < 1.0; }
  /// Steps the gains when control step `k` starts a new gain step; true when they changed.
  bool advance(std::int64_t k, double& left_gain, double& right_gain);

 private:
  double phi_ = 1.0, kick_ = 0.0;
  std::int64_t every_ = 0;
  Rng rng_{0, 0};  // the side stream, past draw_rollout's draws
};

/// A Gamma(shape, 1) variate for 0 < shape < 1 from `rng`: Gamma(shape + 1) by Marsaglia and
/// Tsang's method times U^(1 / shape).
double gamma_below_one(double shape, Rng& rng);

}  // namespace foresight
