#pragma once
/// \file A planar pose in the arena floor frame W (x, y in the floor, z up, origin at the arena
/// centre): the robot's frame B is X_WB = (x_m, y_m, theta_rad).
#include <cmath>

namespace foresight {

/// Pose of the robot centre (middle of the wheel axle, on the floor) in the arena frame.
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;  ///< heading of the robot's +x (forward) axis, counter-clockwise
};

/// Wraps an angle to (-pi, pi].
inline double wrap_angle(double a_rad) {
  a_rad = std::remainder(a_rad, 2.0 * M_PI);
  return a_rad <= -M_PI ? a_rad + 2.0 * M_PI : a_rad;
}

}  // namespace foresight
