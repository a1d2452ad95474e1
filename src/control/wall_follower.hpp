#pragma once
/// \file A controller with memory: a right-hand wall follower, a state machine that finds a
/// wall, keeps it on the robot's right at a set distance, turns away from walls ahead, and
/// searches again when it has lost the wall for a while. It shows a controller whose commands
/// depend on what it saw before, not only on the step's readings.
///
/// Readings (counts, larger is closer): front = max(IR0, IR7), right = IR2 (90 deg right),
/// front-right = IR1 (45 deg).
///   search  drive straight (kCruise, kCruise); a wall on the right (right or front-right >=
///           kSeen) -> follow; a wall ahead (front >= kFrontBlocked) -> turn.
///   follow  steer on the right reading: turn = kGain (kTarget - right), left = kCruise + turn,
///           right = kCruise - turn; front >= kFrontBlocked -> turn; right and front-right below
///           kSeen for kLostAfterS -> search.
///   turn    spin left (-kSpin, kSpin) until front < kFrontClear -> follow; after kTurnAtMostS
///           -> search.
/// Commands are clamped to [-1000, 1000] and rounded half away from zero, as the firmware does.
#include <memory>
#include <string>

#include "foresight/control/controller.hpp"

namespace foresight {

class WallFollowerController final : public Controller {
 public:
  enum class State { search, follow, turn };

  std::unique_ptr<ControllerRun> start() const override;
  std::string name() const override { return "wall_follower"; }

  static constexpr double kCruise = 250.0;     ///< steps/s
  static constexpr double kSpin = 200.0;       ///< steps/s
  static constexpr double kTarget = 600.0;     ///< counts on IR2 while following
  static constexpr double kGain = 0.25;        ///< steps/s per count
  static constexpr int kSeen = 250;            ///< counts: a wall is there
  static constexpr int kFrontBlocked = 900;    ///< counts
  static constexpr int kFrontClear = 500;      ///< counts
  static constexpr double kLostAfterS = 1.0;   ///< s without a wall on the right
  static constexpr double kTurnAtMostS = 3.0;  ///< s of turning before searching again
};

/// A wall follower's run with its state in view (for tests and traces).
class WallFollowerRun final : public ControllerRun {
 public:
  WheelCommand step(const ProximityReadings& p, double t_s) override;
  WallFollowerController::State state() const { return state_; }

 private:
  void enter(WallFollowerController::State s, double t_s);

  WallFollowerController::State state_ = WallFollowerController::State::search;
  double entered_s_ = 0.0;    ///< when the state was entered
  double wall_seen_s_ = 0.0;  ///< when a wall was last on the right
};

}  // namespace foresight
