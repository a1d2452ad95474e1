#pragma once
// The motion models every fidelity shares: how a wheel command becomes a wheel speed (noise,
// limit, lag), how wheel speeds move a planar robot, and when the IR sensors refresh.
//
// Wheel speed, per control step k, for a command c (steps/s) with noise half-width a:
//   target = clamp(c + U(-a, a), -max_speed, max_speed) * 2 pi / steps_per_revolution  (rad/s)
// (the left wheel's noise is drawn before the right's). First-order motor lag with time
// constant tau, over each step of length h:
//   omega <- omega + (target - omega) (1 - exp(-h / tau)),    omega = target when tau = 0
// (exact for a target held over the step). A rollout starts with the wheels at rest.
//
// Planar kinematics with wheel radii r_L, r_R and separation b (the calibrated effective values
// when the calibration has them, else the URDF's):
//   v = (r_L omega_L + r_R omega_R) / 2,  w = (r_R omega_R - r_L omega_L) / b
// (with r_L = r_R = r evaluated as r (omega_L + omega_R) / 2 and r (omega_R - omega_L) / b),
// and over a step dt the exact arc
//   x += v dt sinc(w dt / 2) cos(theta + w dt / 2),  y likewise with sin,  theta += w dt.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "foresight/calibration.hpp"
#include "foresight/controller.hpp"
#include "foresight/pose.hpp"
#include "foresight/rng.hpp"
#include "foresight/robot_model.hpp"

namespace foresight {

/// The wheels as the motion model sees them.
struct WheelGeometry {
  double left_radius_m = 0.0;
  double right_radius_m = 0.0;
  double separation_m = 0.0;
};

/// The calibrated effective geometry when `calibration.wheels.present`, else the URDF's.
WheelGeometry effective_wheels(const RobotModel& robot, const Calibration& calibration);

/// The motor response of both wheels: command to wheel speed, with noise, limit and lag.
class MotorResponse {
 public:
  /// `noise` false disables the wheel-speed noise (the fidelity's wheel_noise axis); `step_s`
  /// is the length of the steps that advance() is called for.
  MotorResponse(const MotorCalibration& motor, bool noise, double step_s);

  /// Draws this control step's targets (rad/s) for `command` from `rng`: two uniform numbers,
  /// left then right, whether or not the noise is on (so that streams do not depend on it).
  void set_command(const WheelCommand& command, Rng& rng) {
    const double lim = max_speed_steps_s_;
    const double left = command.left_steps_s + rng.uniform_symmetric(noise_steps_s_);
    const double right = command.right_steps_s + rng.uniform_symmetric(noise_steps_s_);
    target_left_ = std::clamp(left, -lim, lim) * rad_per_step_;
    target_right_ = std::clamp(right, -lim, lim) * rad_per_step_;
  }

  /// Moves the wheel speeds one step towards the targets (at once when there is no lag).
  void advance() {
    if (lag_factor_ >= 1.0) {
      left_ = target_left_;
      right_ = target_right_;
    } else {
      left_ += (target_left_ - left_) * lag_factor_;
      right_ += (target_right_ - right_) * lag_factor_;
    }
  }

  double left_rad_s() const { return left_; }
  double right_rad_s() const { return right_; }
  double rad_per_step() const { return rad_per_step_; }

 private:
  double rad_per_step_;
  double max_speed_steps_s_;
  double noise_steps_s_;
  double lag_factor_;  // 1 - exp(-h / tau); 1 without lag
  double target_left_ = 0.0, target_right_ = 0.0;
  double left_ = 0.0, right_ = 0.0;
};

/// sin(x)/x, by its series for small angles (exact to double precision for |x| < 0.05).
inline double sinc(double x) {
  const double x2 = x * x;
  if (x2 < 2.5e-3) return 1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0));
  return std::sin(x) / x;
}

/// Body velocities (m/s, rad/s) from wheel speeds (rad/s).
inline void body_velocity(const WheelGeometry& g, double left_rad_s, double right_rad_s, double& v,
                          double& w) {
  if (g.left_radius_m == g.right_radius_m) {
    const double r = g.left_radius_m;
    v = r * (left_rad_s + right_rad_s) / 2.0;
    w = r * (right_rad_s - left_rad_s) / g.separation_m;
  } else {
    v = (g.left_radius_m * left_rad_s + g.right_radius_m * right_rad_s) / 2.0;
    w = (g.right_radius_m * right_rad_s - g.left_radius_m * left_rad_s) / g.separation_m;
  }
}

/// Advances `pose` along the exact arc of velocities (v, w) for `dt_s`; theta stays in (-pi, pi].
inline void advance_arc(Pose2& pose, double v, double w, double dt_s) {
  const double half = w * dt_s / 2.0;
  const double chord = v * dt_s * sinc(half);
  pose.x_m += chord * std::cos(pose.theta_rad + half);
  pose.y_m += chord * std::sin(pose.theta_rad + half);
  pose.theta_rad += 2.0 * half;
  if (pose.theta_rad > M_PI) pose.theta_rad -= 2.0 * M_PI;
  if (pose.theta_rad <= -M_PI) pose.theta_rad += 2.0 * M_PI;
}

/// The IR refresh at control step k: sensors refresh at instants j / refresh_hz and the
/// controller sees the latest refresh, so readings are taken when this index changes; with
/// refresh_hz = 0 every control step refreshes.
inline std::int64_t sensor_refresh_index(std::int64_t k, double refresh_hz) {
  return refresh_hz > 0.0 ? static_cast<std::int64_t>(
                                std::floor(double(k) * kControlPeriodS * refresh_hz + 1e-9))
                          : k;
}

}  // namespace foresight
