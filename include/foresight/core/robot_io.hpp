#pragma once
/// \file What crosses between the e-puck's body and its controller at every control step: eight
/// proximity readings in, two wheel commands out, every 10 ms (../shared/spec/controller.md).
#include <array>

namespace foresight {

/// Number of IR proximity sensors of the e-puck (IR0..IR7, clockwise from front-right).
inline constexpr int kIrSensorCount = 8;

/// Largest value of the e-puck's 12-bit proximity ADC.
inline constexpr int kIrMaxReading = 4095;

/// The eight proximity readings of one control step: 12-bit ADC counts in [0, 4095], larger
/// means closer; index i is IR i (clockwise seen from above, starting front-right).
using ProximityReadings = std::array<int, kIrSensorCount>;

/// Largest wheel command magnitude of the e-puck, steps/s.
inline constexpr int kMaxWheelCommandStepsS = 1000;

/// Wheel speed commands in motor steps per second, in [-1000, 1000] for the e-puck.
struct WheelCommand {
  int left_steps_s = 0;
  int right_steps_s = 0;
  bool operator==(const WheelCommand& o) const {
    return left_steps_s == o.left_steps_s && right_steps_s == o.right_steps_s;
  }
};

/// The control period of the robot: 10 ms (100 Hz); a command holds until the next step.
inline constexpr double kControlPeriodS = 0.01;

}  // namespace foresight
