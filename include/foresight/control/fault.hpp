#pragma once
/// \file Faults of the simulated robot: what a partial motor failure does to its commands.
#include <string>

#include "foresight/control/controller.hpp"
#include "foresight/core/robot_io.hpp"

namespace foresight {

/// A partial motor failure: each wheel's command is multiplied by its scale after the control
/// law and rounded again half away from zero. Healthy is 1 and 1; the recorded fault is
/// left_scale = 0.85.
struct WheelFault {
  double left_scale = 1.0;
  double right_scale = 1.0;
  bool healthy() const { return left_scale == 1.0 && right_scale == 1.0; }
};

/// Applies `fault` to `command` (unchanged when healthy).
inline WheelCommand apply_fault(const WheelCommand& command, const WheelFault& fault) {
  if (fault.healthy()) return command;
  return {round_half_away_from_zero(command.left_steps_s * fault.left_scale),
          round_half_away_from_zero(command.right_steps_s * fault.right_scale)};
}

/// Parses a fault description such as "left=0.85", "right=0.9" or "left=0.85,right=0.95";
/// "none" or "" is healthy. Scales must lie in [0, 2]. Throws FieldError (fault) otherwise.
WheelFault parse_fault(const std::string& text);

}  // namespace foresight
