#pragma once
// What the faults of a scene do while a rollout runs (the composition rules of
// foresight/control/fault.hpp's file note): the effect of the faults whose onset has come
// (FaultEffect), the scene's faults as a schedule of effects (FaultSchedule) and a rollout's
// walk through it (FaultTimeline). The simulators' business, not the API's.
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/rng.hpp"
#include "foresight/control/controller.hpp"
#include "foresight/control/fault.hpp"
#include "foresight/core/robot_io.hpp"

namespace foresight {

/// How an IR sensor's fault shows, from the least to the most: dead wins.
enum class IrFaultMode : std::uint8_t { none, noisy, stuck, dead };

/// What the faults whose onset has come do together (the composition rules of the file note).
struct FaultEffect {
  std::array<double, 2> wheel_scale{1.0, 1.0};  ///< [kLeftWheel], [kRightWheel]
  std::array<double, 2> wheel_bias_steps_s{0.0, 0.0};
  std::array<bool, 2> wheel_stuck{false, false};
  std::array<IrFaultMode, kIrSensorCount> ir{};
  std::array<double, kIrSensorCount> ir_noise_sd{};  ///< counts, for IrFaultMode::noisy
  bool changes_commands = false;  ///< a scale other than 1 or a bias other than 0
  bool stops_a_wheel = false;     ///< a wheel is stuck
  bool changes_readings = false;  ///< a sensor is faulty

  /// The command the robot gives for the control law's `law`.
  WheelCommand command(const WheelCommand& law) const {
    if (!changes_commands) return law;
    return {faulty_command(law.left_steps_s, kLeftWheel),
            faulty_command(law.right_steps_s, kRightWheel)};
  }

  /// Turns a sensor refresh's healthy readings `readings` into the faulty ones. `before` holds the
  /// readings the controller saw until this refresh, `has_before` whether there were any (not
  /// at the rollout's first refresh); noise is drawn from `fault_rng`.
  void apply_to_readings(ProximityReadings& readings, const ProximityReadings& before,
                         bool has_before, Rng& fault_rng) const;

 private:
  int faulty_command(int law_steps_s, int wheel) const;
};

inline int FaultEffect::faulty_command(int law_steps_s, int wheel) const {
  const double lim = kMaxWheelCommandStepsS;
  return round_half_away_from_zero(std::clamp(
      (law_steps_s + wheel_bias_steps_s[std::size_t(wheel)]) * wheel_scale[std::size_t(wheel)],
      -lim, lim));
}

/// The faults of a scene as a schedule of run times: the effect from each distinct onset on.
/// Built once with the immutable scene; rollouts read it through a FaultTimeline.
class FaultSchedule {
 public:
  FaultSchedule() = default;
  /// Throws FieldError as validate() does.
  explicit FaultSchedule(const Faults& faults);

  bool healthy() const { return onsets_s_.empty(); }
  /// The distinct onsets, increasing (s).
  const std::vector<double>& onsets_s() const { return onsets_s_; }
  /// The effect from onsets_s()[j] until the next onset.
  const FaultEffect& effect(std::size_t j) const { return effects_[j]; }
  /// The effect before the first onset: none.
  const FaultEffect& none() const { return none_; }
  /// The effect at run time `t_s`.
  const FaultEffect& at_time(double t_s) const;

  /// The first control step k >= 0 of a rollout that starts at run time t0_s whose time
  /// t0_s + k * 10 ms is at or after onset_s (to within 1 ns, so that 60 s from 50 s is step
  /// 1000); the largest int64 when that is beyond any rollout.
  static std::int64_t onset_step(double onset_s, double t0_s);

 private:
  std::vector<double> onsets_s_;
  std::vector<FaultEffect> effects_;
  FaultEffect none_;
};

/// A rollout's walk through a schedule, step by step: at(k) for k that never decreases. Holds
/// only a pointer and two counters (no allocation).
class FaultTimeline {
 public:
  /// For a rollout that starts at run time t0_s (s).
  FaultTimeline(const FaultSchedule& schedule, double t0_s)
      : schedule_(&schedule), t0_s_(t0_s), current_(&schedule.none()) {
    next_step_ =
        schedule.healthy() ? kNever : FaultSchedule::onset_step(schedule.onsets_s()[0], t0_s);
    advance(0);
  }
  /// The effect at control step k.
  const FaultEffect& at(std::int64_t k) {
    if (k >= next_step_) advance(k);
    return *current_;
  }

 private:
  static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();
  void advance(std::int64_t k) {
    const std::vector<double>& onsets = schedule_->onsets_s();
    while (next_ < onsets.size() && k >= next_step_) {
      current_ = &schedule_->effect(next_);
      ++next_;
      next_step_ = next_ < onsets.size() ? FaultSchedule::onset_step(onsets[next_], t0_s_) : kNever;
    }
  }
  const FaultSchedule* schedule_;
  double t0_s_;
  const FaultEffect* current_;
  std::size_t next_ = 0;  // the next onset to come
  std::int64_t next_step_ = kNever;
};

}  // namespace foresight
