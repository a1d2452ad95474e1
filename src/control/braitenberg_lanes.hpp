#pragma once
// The obstacle-avoidance controller (ObstacleAvoidanceController, ../shared/spec/controller.md)
// for N rollouts side by side (core/lanes.hpp): lane r's commands are, bit for bit, what step()
// gives for lane r's readings.
#include <array>

#include "core/lanes.hpp"
#include "foresight/control/controller.hpp"

namespace foresight {

/// round_half_away_from_zero in each lane, for |x| < 2^31: whole numbers, as doubles.
template <int N>
inline Lanes<N> round_half_away_from_zero(const Lanes<N>& x) {
  using L = Lanes<N>;
  // x - trunc(x) is exact, so the comparisons with 1/2 are too; so are the sums.
  const L whole = truncate(x), fraction = x - whole;
  return select(fraction >= L(0.5), whole + L(1.0),
                select(fraction <= L(-0.5), whole - L(1.0), whole));
}

/// The commands (steps/s, whole numbers) for readings `p`: p[i] holds sensor i's reading
/// (whole counts) in every lane.
template <int N>
inline void obstacle_avoidance_commands(const std::array<Lanes<N>, kIrSensorCount>& p,
                                        Lanes<N>& left_steps_s, Lanes<N>& right_steps_s) {
  using L = Lanes<N>;
  using C = ObstacleAvoidanceController;
  L left(C::kBaseSteps), right(C::kBaseSteps);
  const L threshold(static_cast<double>(C::kThreshold));
  for (int i = 0; i < kIrSensorCount; ++i) {
    // Where a reading is not above the threshold its lane keeps its sums as they are.
    const typename L::Mask seen = p[i] > threshold;
    left = select(seen, left + L(C::kLeftWeights[i]) * p[i], left);
    right = select(seen, right + L(C::kLeftWeights[kIrSensorCount - 1 - i]) * p[i], right);
  }
  const L lim(kMaxWheelCommandStepsS), low(-kMaxWheelCommandStepsS);
  left_steps_s = round_half_away_from_zero(minimum(maximum(left, low), lim));
  right_steps_s = round_half_away_from_zero(minimum(maximum(right, low), lim));
}

}  // namespace foresight
