#pragma once
/// \file A tracked run with the onset of its fault, if it has one: what detection, ROC and the
/// spread's calibration are measured on.
#include <optional>

#include "foresight/track/tracked_pose.hpp"

namespace foresight {

/// A tracked run (the robot centre) with the onset of its fault (unset: a healthy run), on the
/// run's clock.
struct LabelledTrack {
  RobotTrack track;
  std::optional<double> onset_s;
};

}  // namespace foresight
