#pragma once
/// \file Fitting the motion model (the motor and wheel sections of calibration.hpp, and the
/// tracked pivot) to tracked runs and the robot's own logs of the same runs.
///
/// Input: the logged wheel commands (onboard_log.hpp) drive the model; the tracked pivot poses
/// (tracked_pose.hpp, read with a zero pivot) are what it must reproduce. The model is the one
/// every simulator uses (src/rollout/planar_motion.hpp): per 10 ms control step the wheel speed
/// follows its command c (steps/s) with first-order lag tau,
///     omega <- omega + (c 2 pi / N - omega) (1 - exp(-dt / tau)),
/// the body moves with v = (r_L omega_L + r_R omega_R) / 2, w = (r_R omega_R - r_L omega_L) / b
/// along the exact arc, and the tracking system sees the pivot p_B = (px, py) of the body:
///     tracked position = centre + R(theta) p_B,  tracked heading = theta.
/// 1. Geometry, lag and pivot (r_L, r_R, b, tau, px, py) by nonlinear least squares (Ceres,
///    Levenberg-Marquardt, Huber loss) over short segments: each starts from the tracked pose
///    (moved from the pivot to the centre with the current p_B), with the wheel speeds the lag
///    leaves after the preceding `warmup_s` of commands, is simulated through the logged
///    commands, and is compared with the tracked pivot at `checkpoints` evenly spaced instants:
///        r = (predicted pivot - tracked pivot) / position_sd,  wrap(theta - theta_t) / heading_sd.
///    Segments that come within `wall_margin_m` of the wall (where the robot slides along it),
///    that span a gap in the log or in the tracking, are left out.
/// 2. Wheel-speed noise: on windows of constant, equal commands (open space, straight driving)
///    the heading change minus the model's has a variance that grows linearly with the window
///    length T: var = v_0 + s T, where v_0 = 2 sigma_track^2 (tracking noise at both ends) and
///        s = dt sigma^2 (r_L^2 + r_R^2) (2 pi / N)^2 / b^2
///    for independent wheel noise of standard deviation sigma (steps/s) per control step. The
///    minimal model's uniform noise half-width is a = sqrt(3) sigma.
#include <string>
#include <vector>

#include "foresight/export.hpp"
#include "foresight/model/calibration.hpp"
#include "foresight/model/robot_model.hpp"
#include "foresight/track/onboard_log.hpp"
#include "foresight/track/tracked_pose.hpp"

namespace foresight {

/// One run: the tracked pivot (a RobotTrack read with a zero pivot) and the robot's log.
struct MotionRun {
  RobotTrack pivot_track;
  OnboardLog log;
};

/// Throws InputError naming both files unless `log` belongs to `track`: their time spans must
/// overlap by at least 90% of the longer one and start within 1 s of each other.
FORESIGHT_API void check_matching_logs(const RobotTrack& track, const OnboardLog& log);

/// Settings of the fit.
struct MotionFitOptions {
  double segment_s = 1.0;        ///< length of a fitted segment
  double segment_step_s = 0.5;   ///< spacing of segment starts
  int checkpoints = 4;           ///< compared instants per segment (the last at its end)
  double warmup_s = 0.5;         ///< commands before a segment that set its wheel speeds
  double wall_margin_m = 0.01;   ///< segments whose pivot comes this close to the wall are left out
  double position_sd_m = 0.002;  ///< residual scale of a position
  double heading_sd_rad = 0.02;  ///< residual scale of a heading
  double robust_scale = 3.0;     ///< Huber scale, in residual scales
  double max_gap_s = 0.05;       ///< tracking gaps bridged by interpolation
  /// Largest RMS heading error at a run's checkpoints, with the fitted parameters, for the run's
  /// log to count as the log of its tracked run. Measured on the recorded runs
  /// (../shared/data/recorded, 1 s segments, 4 checkpoints): each healthy run fitted alone with
  /// its own log 0.0032 to 0.0044 rad (19 runs: 15 repeats, 4 long runs), and 0.0032 to 0.0068
  /// rad when all 19 are fitted together; a tracking paired with another run's log (132 pairs of
  /// equal length that the fit gets through) 0.0051 to 0.132 rad, median 0.055; every pair of
  /// long runs at least 0.056; in a joint fit of 17 good pairs and 2 swapped ones, the swapped
  /// runs 0.075 and 0.100, the good ones at most 0.0067. 0.015 rad is 2.2 times the worst
  /// consistent run and a quarter of the median swapped one; the 31 swapped pairs below it are
  /// repeats from one placed start whose runs nearly coincide (their logs differ little), and
  /// are not told apart from consistent ones.
  double max_run_heading_rms_rad = 0.015;
  std::vector<double> noise_windows_s{0.2, 0.4, 0.6, 0.8, 1.0};  ///< window lengths of step 2
};

/// What the fit found, with one standard error per parameter.
struct MotionFit {
  WheelGeometryCalibration wheels;  ///< present = true
  double lag_time_constant_s = 0.0;
  TrackingCalibration pivot;
  double wheel_speed_noise_steps_s = 0.0;  ///< uniform half-width a
  double tracking_heading_sd_rad = 0.0;    ///< from the intercept v_0

  WheelGeometryCalibration wheels_se;
  double lag_time_constant_se_s = 0.0;
  TrackingCalibration pivot_se;
  double wheel_speed_noise_se_steps_s = 0.0;

  double residual_rms_position_m = 0.0;  ///< checkpoint position errors of the fitted model
  double residual_rms_heading_rad = 0.0;
  int segments = 0;
  int noise_windows = 0;  ///< windows used in step 2, all lengths together
  bool converged = false;
};

/// Fits the motion model to `runs`; `nominal` gives the starting geometry, `motor` the steps
/// per revolution and speed limit, `free_radius_m` the radius within which the robot centre is
/// free (arena radius minus body radius). Throws InputError (naming `origin`) when there are too
/// few usable segments (fewer than 20) or windows (fewer than 10 of each length), or when the
/// fit fails or ends with a wheel radius, the separation or the pivot at the end of its range
/// (0.2 to 5 times nominal, +-50 mm); and (naming the run's log and tracking) when a run's heading
/// residual exceeds `max_run_heading_rms_rad`: its log does not drive its tracking (another run's
/// log, wheels mirrored, the wrong rigid body or up axis).
FORESIGHT_API MotionFit fit_motion(const std::vector<MotionRun>& runs, const RobotModel& nominal,
                                   const MotorCalibration& motor, double free_radius_m,
                                   const MotionFitOptions& options, const std::string& origin);

}  // namespace foresight
