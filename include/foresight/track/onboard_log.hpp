#pragma once
/// \file The robot's own log (`NAME.onboard.csv`): per 10 ms control step, the IR readings the
/// controller used and the wheel commands it gave, on the same clock as the tracking export.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "foresight/control/controller.hpp"
#include "foresight/export.hpp"
#include "foresight/model/robot_model.hpp"

namespace foresight {

/// An on-board log: parallel vectors, one entry per logged control step.
struct OnboardLog {
  std::string source_file;                          ///< the path it was read from, for messages
  std::vector<double> t_s;                          ///< strictly increasing
  std::vector<std::array<int, kIrSensorCount>> ir;  ///< raw readings ir0..ir7, 0..4095
  std::vector<int> left_steps_s;                    ///< left wheel command, -1000..1000 steps/s
  std::vector<int> right_steps_s;                   ///< right wheel command, -1000..1000 steps/s

  std::size_t size() const { return t_s.size(); }
};

/// Reads an on-board log. The header must be exactly
/// `time_s,ir0,ir1,ir2,ir3,ir4,ir5,ir6,ir7,left_steps_s,right_steps_s`; each row holds a finite
/// time and integer readings and commands; blank lines are skipped. The logging period is not
/// enforced (rows may be missing). Throws InputError `file:line: what` for an empty, binary or
/// truncated file (no line break after the last row), a wrong header, no data rows, a row with
/// another number of fields, non-numeric, NaN or fractional text, a reading outside 0..4095, a
/// command outside -1000..1000, or time that does not strictly increase.
FORESIGHT_API OnboardLog read_onboard_log(const std::string& path);

/// The text of `log` as a robot writes it, which read_onboard_log reads back to equal values
/// (times rounded to the millisecond, with three decimals). Throws InputError for what the
/// reader would refuse: no rows, columns of different lengths, times that are not finite or do not
/// increase by at least 1 ms, a reading outside 0..4095 or a command outside -1000..1000.
FORESIGHT_API std::string format_onboard_log(const OnboardLog& log);

}  // namespace foresight
