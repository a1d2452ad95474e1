// The right-hand wall follower (see control/wall_follower.hpp).
#include "control/wall_follower.hpp"

#include <algorithm>

namespace foresight {
namespace {

using State = WallFollowerController::State;
using W = WallFollowerController;

WheelCommand command(double left, double right) {
  const double lim = kMaxWheelCommandStepsS;
  return {round_half_away_from_zero(std::clamp(left, -lim, lim)),
          round_half_away_from_zero(std::clamp(right, -lim, lim))};
}

}  // namespace

std::unique_ptr<ControllerRun> WallFollowerController::start() const {
  return std::make_unique<WallFollowerRun>();
}

void WallFollowerRun::enter(State s, double t_s) {
  state_ = s;
  entered_s_ = t_s;
}

WheelCommand WallFollowerRun::step(const ProximityReadings& p, double t_s) {
  const int front = std::max(p[0], p[7]);
  const bool wall_right = p[2] >= W::kSeen || p[1] >= W::kSeen;
  if (wall_right) wall_seen_s_ = t_s;
  switch (state_) {
    case State::search:
      if (front >= W::kFrontBlocked) {
        enter(State::turn, t_s);
      } else if (wall_right) {
        enter(State::follow, t_s);
      }
      break;
    case State::follow:
      if (front >= W::kFrontBlocked) {
        enter(State::turn, t_s);
      } else if (t_s - wall_seen_s_ >= W::kLostAfterS) {
        enter(State::search, t_s);
      }
      break;
    case State::turn:
      if (front < W::kFrontClear) {
        enter(State::follow, t_s);
        wall_seen_s_ = t_s;  // the wall it turned from is on its right now
      } else if (t_s - entered_s_ >= W::kTurnAtMostS) {
        enter(State::search, t_s);
      }
      break;
  }
  switch (state_) {
    case State::search:
      return command(W::kCruise, W::kCruise);
    case State::follow: {
      const double turn = W::kGain * (W::kTarget - double(p[2]));
      return command(W::kCruise + turn, W::kCruise - turn);
    }
    case State::turn:
      return command(-W::kSpin, W::kSpin);
  }
  return command(0.0, 0.0);
}

}  // namespace foresight
