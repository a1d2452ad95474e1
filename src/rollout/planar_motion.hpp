#pragma once
// The motion models every fidelity shares: how a wheel command becomes a wheel speed (noise,
// limit, lag), how wheel speeds move a planar robot, and when the IR sensors refresh.
//
// Wheel speed, per control step k, for a command c (steps/s) with noise half-width a:
//   target = clamp(c + U(-a, a), -max_speed, max_speed) * 2 pi / steps_per_revolution  (rad/s)
// (both wheels' noise from one draw, the left wheel's from its low 32 bits). First-order motor lag
// with time constant tau, over each step of length h:
//   omega <- omega + (target - omega) (1 - exp(-h / tau)),    omega = target when tau = 0
// (exact for a target held over the step). A rollout starts with the wheels at rest, or at their
// first targets when it starts moving (StartPose::moving).
//
// Planar kinematics with wheel radii r_L, r_R and separation b (the calibrated effective values
// when the calibration has them, else the URDF's):
//   v = (r_L omega_L + r_R omega_R) / 2,  w = (r_R omega_R - r_L omega_L) / b
// and over a step dt the exact arc
//   x += v dt sinc(w dt / 2) cos(theta + w dt / 2),  y likewise with sin,  theta += w dt.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/lanes.hpp"
#include "foresight/control/controller.hpp"
#include "foresight/core/pose.hpp"
#include "foresight/core/rng.hpp"
#include "foresight/model/calibration.hpp"
#include "foresight/model/robot_model.hpp"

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

  /// Draws this control step's targets (rad/s) for `command` from `rng`: one 64-bit draw for
  /// both wheels' uniform noise (32 bits each: a resolution of 2^-31 of the amplitude), whether
  /// or not the noise is on (so that streams do not depend on it).
  void set_command(const WheelCommand& command, Rng& rng) {
    const double lim = max_speed_steps_s_;
    double u_left, u_right;
    rng.symmetric_pair(u_left, u_right);
    const double left = command.left_steps_s + noise_steps_s_ * u_left;
    const double right = command.right_steps_s + noise_steps_s_ * u_right;
    target_left_ = std::clamp(left, -lim, lim) * rad_per_step_left_;
    target_right_ = std::clamp(right, -lim, lim) * rad_per_step_right_;
  }

  /// Scales each wheel's speed by its gain (1: as commanded), e.g. a rollout's drawn gains.
  void set_gains(double left_gain, double right_gain) {
    rad_per_step_left_ = rad_per_step_ * left_gain;
    rad_per_step_right_ = rad_per_step_ * right_gain;
  }

  /// Stops the stuck wheels (a fault): their targets and speeds are 0 until the next
  /// set_command, which the caller follows with stop() again while they stay stuck.
  void stop(bool left, bool right) {
    if (left) target_left_ = left_ = 0.0;
    if (right) target_right_ = right_ = 0.0;
  }

  /// Puts the wheel speeds at the targets: wheels that have been driving at them for long.
  void settle() {
    left_ = target_left_;
    right_ = target_right_;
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

 private:
  double rad_per_step_;
  double rad_per_step_left_, rad_per_step_right_;  // with the wheels' gains
  double max_speed_steps_s_;
  double noise_steps_s_;
  double lag_factor_;  // 1 - exp(-h / tau); 1 without lag
  double target_left_ = 0.0, target_right_ = 0.0;
  double left_ = 0.0, right_ = 0.0;
};

/// Body velocities (m/s, rad/s) from wheel speeds (rad/s) as four products:
///   v = kv_l omega_L + kv_r omega_R,  w = kw_r omega_R - kw_l omega_L,  kv = r / 2, kw = r / b.
struct BodyVelocityFactors {
  explicit BodyVelocityFactors(const WheelGeometry& g)
      : kv_l(g.left_radius_m / 2.0),
        kv_r(g.right_radius_m / 2.0),
        kw_l(g.left_radius_m / g.separation_m),
        kw_r(g.right_radius_m / g.separation_m) {}
  void apply(double left_rad_s, double right_rad_s, double& v, double& w) const {
    v = kv_l * left_rad_s + kv_r * right_rad_s;
    w = kw_r * right_rad_s - kw_l * left_rad_s;
  }
  double kv_l, kv_r, kw_l, kw_r;
};

/// A heading's cosine and sine, carried along with the pose through a rollout so that no step
/// needs to evaluate them (the simulators' hot path).
struct HeadingCosSin {
  double c = 1.0;
  double s = 0.0;
};

inline HeadingCosSin heading_cos_sin(double theta_rad) {
  return {std::cos(theta_rad), std::sin(theta_rad)};
}

/// N planar poses side by side, each with its heading's cosine and sine.
template <int N>
struct PlanarLanes {
  Lanes<N> x_m, y_m, theta_rad;
  Lanes<N> c, s;  // cos and sin of theta_rad

  /// Every lane at `pose`, whose heading's cosine and sine are `h`.
  PlanarLanes(const Pose2& pose, const HeadingCosSin& h)
      : x_m(pose.x_m), y_m(pose.y_m), theta_rad(pose.theta_rad), c(h.c), s(h.s) {}
  /// Every lane at `pose`.
  explicit PlanarLanes(const Pose2& pose) : PlanarLanes(pose, heading_cos_sin(pose.theta_rad)) {}
  /// Lane r at poses[r].
  explicit PlanarLanes(const Pose2 (&poses)[N]) {
    double x[N], y[N], t[N], cs[N], sn[N];
    for (int r = 0; r < N; ++r) {
      const HeadingCosSin h = heading_cos_sin(poses[r].theta_rad);
      x[r] = poses[r].x_m, y[r] = poses[r].y_m, t[r] = poses[r].theta_rad, cs[r] = h.c, sn[r] = h.s;
    }
    x_m = Lanes<N>::of(x), y_m = Lanes<N>::of(y), theta_rad = Lanes<N>::of(t);
    c = Lanes<N>::of(cs), s = Lanes<N>::of(sn);
  }
  Pose2 pose(int r) const { return {x_m[r], y_m[r], theta_rad[r]}; }
};

/// Advances each lane's pose along the exact arc of its velocities (v, w) for `dt_s` (theta
/// stays in (-pi, pi]), carrying its heading's cosine and sine along: the directions at
/// mid-step and at the end come from them by angle addition with the half step angle, whose sine
/// and cosine (and sinc) are series for the small angles of a 10 ms step (exact to double
/// precision for |w dt / 2| < 0.025), and they are renormalised to first order each step, so they
/// stay the heading's cosine and sine to within rounding.
template <int N>
inline void advance_arcs(PlanarLanes<N>& p, const Lanes<N>& v, const Lanes<N>& w, double dt_s) {
  using L = Lanes<N>;
  const L half = w * L(dt_s) * L(0.5);
  const L x2 = half * half;
  // |half| < 0.025 (the e-puck's fastest turn, 4.9 rad/s, gives 0.0243 in 10 ms): the first
  // omitted Taylor terms, x^8 / 9! of sinc and x^8 / 8! of cos, are below 4e-18. Horner in x^2
  // with the coefficients as constants: products only (a division is a long wait on this chain
  // of dependent operations).
  const L one(1.0);
  const L s3(-1.0 / 6.0), s5(1.0 / 120.0), s7(-1.0 / 5040.0);
  const L c2(-1.0 / 2.0), c4(1.0 / 24.0), c6(-1.0 / 720.0);
  L sinc_half = one + x2 * (s3 + x2 * (s5 + x2 * s7));
  L ch = one + x2 * (c2 + x2 * (c4 + x2 * c6));
  if (const int large = bits(not_less(x2, L(6.25e-4))); large != 0) {
    // A turn no e-puck makes in one step: the library's sine and cosine in those lanes.
    double sinc[N], cosine[N];
    for (int r = 0; r < N; ++r) {
      const bool series = !(large & (1 << r));
      sinc[r] = series ? sinc_half[r] : std::sin(half[r]) / half[r];
      cosine[r] = series ? ch[r] : std::cos(half[r]);
    }
    sinc_half = L::of(sinc);
    ch = L::of(cosine);
  }
  const L sh = half * sinc_half;
  const L chord = v * L(dt_s) * sinc_half;
  const L mid_c = p.c * ch - p.s * sh, mid_s = p.s * ch + p.c * sh;
  p.x_m = p.x_m + chord * mid_c;
  p.y_m = p.y_m + chord * mid_s;
  const L end_c = mid_c * ch - mid_s * sh, end_s = mid_s * ch + mid_c * sh;
  const L k = L(1.5) - L(0.5) * (end_c * end_c + end_s * end_s);
  p.c = end_c * k;
  p.s = end_s * k;
  p.theta_rad = p.theta_rad + L(2.0) * half;
  const L pi(M_PI), two_pi(2.0 * M_PI);
  p.theta_rad = select(p.theta_rad > pi, p.theta_rad - two_pi, p.theta_rad);
  p.theta_rad = select(p.theta_rad <= L(-M_PI), p.theta_rad + two_pi, p.theta_rad);
}

/// advance_arcs for one pose `pose` and its heading's cosine and sine `h`.
inline void advance_arc(Pose2& pose, HeadingCosSin& h, double v, double w, double dt_s) {
  PlanarLanes<1> p(pose, h);
  advance_arcs(p, Lanes<1>(v), Lanes<1>(w), dt_s);
  pose = p.pose(0);
  h = {p.c[0], p.s[0]};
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
