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
#include "foresight/control/fault.hpp"
#include "foresight/core/pose.hpp"
#include "foresight/core/rng.hpp"
#include "foresight/model/calibration.hpp"
#include "foresight/model/robot_model.hpp"

namespace foresight {

/// The wheels as the motion model sees them.
struct WheelGeometry {
  double left_radius_m = 0.0, right_radius_m = 0.0, separation_m = 0.0;
};

/// The calibrated effective geometry when `calibration.wheels.present`, else the URDF's.
WheelGeometry effective_wheels(const RobotModel& robot, const Calibration& calibration);

/// What both wheels' motor response takes from the calibration (constant through a rollout).
struct MotorSettings {
  /// `noise` false disables the wheel-speed noise (the fidelity's wheel_noise axis); `step_s`
  /// is the length of the steps that advance() is called for.
  MotorSettings(const MotorCalibration& motor, bool noise, double step_s);
  double rad_per_step;       // 2 pi / steps per revolution
  double max_speed_steps_s;  // the motor limit
  double noise_steps_s;      // the half-width a of the speed noise; 0 without noise
  double lag_factor;         // 1 - exp(-h / tau); 1 without lag
};

/// The motor response of both wheels of N rollouts side by side (core/lanes.hpp): command to
/// wheel speed, with noise, limit and lag; each lane's arithmetic is what it would be alone.
template <int N>
class MotorLanes {
 public:
  using L = Lanes<N>;
  explicit MotorLanes(const MotorSettings& settings)
      : settings_(settings),
        rad_per_step_left_(settings.rad_per_step),
        rad_per_step_right_(settings.rad_per_step) {}

  /// This control step's targets (rad/s) for the commands (steps/s, whole numbers) and the
  /// wheels' uniform noise u in [-1, 1).
  void set_targets(const L& left_steps_s, const L& right_steps_s, const L& u_left,
                   const L& u_right) {
    const L lim(settings_.max_speed_steps_s), noise(settings_.noise_steps_s);
    const L left = left_steps_s + noise * u_left, right = right_steps_s + noise * u_right;
    target_left_ =
        minimum(maximum(left, L(-settings_.max_speed_steps_s)), lim) * rad_per_step_left_;
    target_right_ =
        minimum(maximum(right, L(-settings_.max_speed_steps_s)), lim) * rad_per_step_right_;
  }
  /// Scales each wheel's speed by its gain (1: as commanded), e.g. the rollouts' drawn gains.
  void set_gains(const L& left_gain, const L& right_gain) {
    rad_per_step_left_ = L(settings_.rad_per_step) * left_gain;
    rad_per_step_right_ = L(settings_.rad_per_step) * right_gain;
  }
  /// Stops the stuck wheels of every lane (a fault): their targets and speeds are 0 until the
  /// next set_targets, which the caller follows with stop() again while they stay stuck.
  void stop(bool left, bool right) {
    if (left) target_left_ = left_ = L(0.0);
    if (right) target_right_ = right_ = L(0.0);
  }
  /// Puts the wheel speeds at the targets: wheels that have been driving at them for long.
  void settle() {
    left_ = target_left_;
    right_ = target_right_;
  }
  /// Moves the wheel speeds one step towards the targets (at once when there is no lag).
  void advance() {
    if (settings_.lag_factor >= 1.0) {
      settle();
    } else {
      const L lag(settings_.lag_factor);
      left_ = left_ + (target_left_ - left_) * lag;
      right_ = right_ + (target_right_ - right_) * lag;
    }
  }
  const L& left_rad_s() const { return left_; }
  const L& right_rad_s() const { return right_; }

 private:
  MotorSettings settings_;
  L rad_per_step_left_, rad_per_step_right_;  // with the wheels' gains
  L target_left_{0.0}, target_right_{0.0};
  L left_{0.0}, right_{0.0};
};

/// One rollout's motor response (MotorLanes of one lane), driven by wheel commands.
class MotorResponse {
 public:
  MotorResponse(const MotorCalibration& motor, bool noise, double step_s)
      : lanes_(MotorSettings(motor, noise, step_s)) {}

  /// Draws this control step's targets (rad/s) for `command` from `rng`: one 64-bit draw for
  /// both wheels' uniform noise (32 bits each: a resolution of 2^-31 of the amplitude), whether
  /// or not the noise is on (so that streams do not depend on it).
  void set_command(const WheelCommand& command, Rng& rng) {
    double u_left, u_right;
    rng.symmetric_pair(u_left, u_right);
    lanes_.set_targets(Lanes<1>(double(command.left_steps_s)),
                       Lanes<1>(double(command.right_steps_s)), Lanes<1>(u_left),
                       Lanes<1>(u_right));
  }
  /// The command the faults' `effect` makes of the control law's `law`, set as above, with the
  /// wheels the effect holds stuck stopped; returns that command.
  WheelCommand set_faulty_command(const FaultEffect& effect, const WheelCommand& law, Rng& rng) {
    const WheelCommand command = effect.command(law);
    set_command(command, rng);
    if (effect.stops_a_wheel) stop(effect.wheel_stuck[kLeftWheel], effect.wheel_stuck[kRightWheel]);
    return command;
  }
  void set_gains(double left_gain, double right_gain) {
    lanes_.set_gains(Lanes<1>(left_gain), Lanes<1>(right_gain));
  }
  void stop(bool left, bool right) { lanes_.stop(left, right); }
  void settle() { lanes_.settle(); }
  void advance() { lanes_.advance(); }
  double left_rad_s() const { return lanes_.left_rad_s()[0]; }
  double right_rad_s() const { return lanes_.right_rad_s()[0]; }

 private:
  MotorLanes<1> lanes_;
};

/// Body velocities (m/s, rad/s) from wheel speeds (rad/s) as four products:
///   v = kv_l omega_L + kv_r omega_R,  w = kw_r omega_R - kw_l omega_L,  kv = r / 2, kw = r / b.
struct BodyVelocityFactors {
  explicit BodyVelocityFactors(const WheelGeometry& g)
      : kv_l(g.left_radius_m / 2.0),
        kv_r(g.right_radius_m / 2.0),
        kw_l(g.left_radius_m / g.separation_m),
        kw_r(g.right_radius_m / g.separation_m) {}
  /// For T = double, or Lanes<N> of N rollouts.
  template <class T>
  void apply(const T& left_rad_s, const T& right_rad_s, T& v, T& w) const {
    v = T(kv_l) * left_rad_s + T(kv_r) * right_rad_s;
    w = T(kw_r) * right_rad_s - T(kw_l) * left_rad_s;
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

/// The sensor refreshes of one rollout, with its faults: at each control step, when the refresh
/// index changes, `read` takes the healthy readings into `ir` and the step's fault effect turns
/// them into the faulty ones (from the readings the controller saw until then; noise drawn from
/// `fault_rng`). The simulators that step one rollout at a time share it.
class SensorRefresh {
 public:
  explicit SensorRefresh(double refresh_hz) : refresh_hz_(refresh_hz) {}

  /// Control step `k`: `read(ir)` and the faults when the sensors refresh at k, else nothing.
  template <typename Read>
  void at_step(std::int64_t k, const FaultEffect& effect, Rng& fault_rng, ProximityReadings& ir,
               Read&& read) {
    const std::int64_t refresh = sensor_refresh_index(k, refresh_hz_);
    if (refresh == last_refresh_) return;
    const ProximityReadings before = ir;
    read(ir);
    if (effect.changes_readings)
      effect.apply_to_readings(ir, before, last_refresh_ >= 0, fault_rng);
    last_refresh_ = refresh;
  }

 private:
  double refresh_hz_;
  std::int64_t last_refresh_ = -1;  // none yet
};

}  // namespace foresight
