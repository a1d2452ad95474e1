#pragma once
/// \file The robot's controller: eight proximity readings in, two wheel commands out, every
/// control step; per rollout, with whatever it remembers.
#include <algorithm>
#include <array>
#include <memory>
#include <string>

#include "foresight/core/robot_io.hpp"
#include "foresight/export.hpp"

namespace foresight {

/// One rollout's controller: created fresh for each rollout (Controller::start) and stepped once
/// a control step with that step's readings and time; it may remember what it saw (a state
/// machine, a timer). It belongs to its rollout alone, so it needs no locking, and rollouts
/// never share state, whatever the thread count.
class FORESIGHT_API ControllerRun {
 public:
  virtual ~ControllerRun() = default;
  /// The commands for readings `p` at time `t_s` (seconds since the rollout's start: the
  /// control step's index times kControlPeriodS).
  virtual WheelCommand step(const ProximityReadings& p, double t_s) = 0;
};

/// A controller: immutable and shared by all rollouts, each of which steps its own run.
class FORESIGHT_API Controller {
 public:
  virtual ~Controller() = default;
  /// A fresh run, for one rollout (called once a rollout, before its first step).
  virtual std::unique_ptr<ControllerRun> start() const = 0;
  /// Its name, as --controller takes it (controllers.hpp).
  virtual std::string name() const = 0;
};

/// A controller without memory: the commands are a function of the step's readings alone.
class FORESIGHT_API StatelessController : public Controller {
 public:
  /// The commands for readings `p` (thread-safe; the hot path: no allocation).
  virtual WheelCommand step(const ProximityReadings& p) const = 0;
  /// A run that calls step(p).
  std::unique_ptr<ControllerRun> start() const override;
};

/// Rounds half away from zero (2.5 -> 3, -2.5 -> -3), as the robot's firmware does; for
/// |value| < 2^31 (wheel commands are within +-2000). Inline: it is on every control step.
inline int round_half_away_from_zero(double value) {
  // value - trunc(value) is exact, so the comparisons with 1/2 are too.
  const long long whole = static_cast<long long>(value);
  const double fraction = value - static_cast<double>(whole);
  return static_cast<int>(whole) + (fraction >= 0.5 ? 1 : 0) - (fraction <= -0.5 ? 1 : 0);
}

/// The obstacle-avoidance Braitenberg controller of ../shared/spec/controller.md (normative):
///   left  = base + sum_{i: p[i] > threshold} WL[i] p[i],  right likewise with WR[i] = WL[7-i],
///   each clamped to [-1000, 1000] and rounded half away from zero;
/// threshold 300 counts, base 200 steps/s, WL = [-2.2, -1.4, -0.3, 0, 0, 0.1, 0.7, 1.1].
class FORESIGHT_API ObstacleAvoidanceController final : public StatelessController {
 public:
  std::string name() const override { return "braitenberg"; }
  /// Inline, so that a simulator that knows the controller can call it without the interface.
  WheelCommand step(const ProximityReadings& p) const override {
    double left = kBaseSteps;
    double right = kBaseSteps;
    for (int i = 0; i < kIrSensorCount; ++i) {
      if (p[i] > kThreshold) {
        left += kLeftWeights[i] * p[i];
        right += kLeftWeights[kIrSensorCount - 1 - i] * p[i];
      }
    }
    const double lim = kMaxWheelCommandStepsS;
    return {round_half_away_from_zero(std::clamp(left, -lim, lim)),
            round_half_away_from_zero(std::clamp(right, -lim, lim))};
  }

  static constexpr int kThreshold = 300;
  static constexpr double kBaseSteps = 200.0;
  static constexpr std::array<double, kIrSensorCount> kLeftWeights{-2.2, -1.4, -0.3, 0.0,
                                                                   0.0,  0.1,  0.7,  1.1};
};

}  // namespace foresight
