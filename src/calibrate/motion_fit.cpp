#include "foresight/calibrate/motion_fit.hpp"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "foresight/core/error.hpp"
#include "foresight/track/tracked_pose.hpp"
#include "rollout/planar_motion.hpp"

namespace foresight {
namespace {

constexpr int kParams = 6;
enum Param { kLeftRadius, kRightRadius, kSeparation, kLag, kPivotX, kPivotY };
constexpr int kMaxCheckpoints = 8;

bool steady_logging(const OnboardLog& log, std::size_t from, std::size_t to) {
  for (std::size_t k = from; k < to; ++k) {
    const double dt = log.t_s[k + 1] - log.t_s[k];
    if (dt < 0.5 * kControlPeriodS || dt > 1.5 * kControlPeriodS) return false;
  }
  return true;
}

/// One fitted segment: the commands from the warm-up on, the tracked pivot at its start and at
/// its checkpoints.
struct Segment {
  std::size_t run = 0;                 // index of its run
  std::vector<WheelCommand> commands;  // warm-up steps first
  int warmup_steps = 0;
  Pose2 start_pivot;
  std::vector<int> checkpoint_step;  // steps after the start
  std::vector<Pose2> checkpoint_pivot;
};

// The segment simulated with parameters x: the predicted pivot at each checkpoint.
void simulate(const Segment& seg, const double* x, const MotorCalibration& base,
              std::vector<Pose2>& out) {
  MotorCalibration motor = base;
  motor.wheel_speed_noise_steps_s = 0.0;
  motor.lag_time_constant_s = std::max(0.0, x[kLag]);
  MotorResponse response(motor, false, kControlPeriodS);
  Rng rng(0, 0);  // the noise is off; set_command still draws
  const BodyVelocityFactors velocity(
      WheelGeometry{x[kLeftRadius], x[kRightRadius], x[kSeparation]});
  Pose2 pose = robot_pose_from_pivot(seg.start_pivot, {x[kPivotX], x[kPivotY]});
  HeadingCosSin heading = heading_cos_sin(pose.theta_rad);
  out.clear();
  std::size_t next = 0;
  for (std::size_t k = 0; k < seg.commands.size(); ++k) {
    response.set_command(seg.commands[k], rng);
    response.advance();
    const int after = int(k) + 1 - seg.warmup_steps;
    if (after <= 0) continue;
    double v, w;
    velocity.apply(response.left_rad_s(), response.right_rad_s(), v, w);
    advance_arc(pose, heading, v, w, kControlPeriodS);
    if (next < seg.checkpoint_step.size() && after == seg.checkpoint_step[next]) {
      out.push_back(pivot_pose_from_robot(pose, {x[kPivotX], x[kPivotY]}));
      ++next;
    }
  }
}

struct SegmentResidual {
  const Segment* seg;
  MotorCalibration motor;
  double position_sd_m, heading_sd_rad;

  bool operator()(const double* x, double* r) const {
    std::vector<Pose2> predicted;
    simulate(*seg, x, motor, predicted);
    for (std::size_t j = 0; j < std::size_t(kMaxCheckpoints); ++j) {
      double* rj = r + 3 * j;
      if (j >= predicted.size()) {
        rj[0] = rj[1] = rj[2] = 0.0;
        continue;
      }
      const Pose2& t = seg->checkpoint_pivot[j];
      rj[0] = (predicted[j].x_m - t.x_m) / position_sd_m;
      rj[1] = (predicted[j].y_m - t.y_m) / position_sd_m;
      rj[2] = wrap_angle(predicted[j].theta_rad - t.theta_rad) / heading_sd_rad;
    }
    return true;
  }
};

std::vector<Segment> make_segments(const std::vector<MotionRun>& runs, double free_radius_m,
                                   const MotionFitOptions& o) {
  require_max_gap(o.max_gap_s);
  const int steps = std::max(1, int(std::lround(o.segment_s / kControlPeriodS)));
  const int stride = std::max(1, int(std::lround(o.segment_step_s / kControlPeriodS)));
  const int warmup = std::max(0, int(std::lround(o.warmup_s / kControlPeriodS)));
  const int checkpoints = std::clamp(o.checkpoints, 1, kMaxCheckpoints);
  const double limit = free_radius_m - o.wall_margin_m;
  std::vector<Segment> out;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const MotionRun& run = runs[r];
    const OnboardLog& log = run.log;
    for (std::size_t k0 = std::size_t(warmup); k0 + std::size_t(steps) < log.size();
         k0 += std::size_t(stride)) {
      if (!steady_logging(log, k0 - std::size_t(warmup), k0 + std::size_t(steps))) continue;
      Segment seg;
      seg.run = r;
      seg.warmup_steps = warmup;
      bool ok = true;
      // Away from the wall at every 10th step, tracked at the start and every checkpoint.
      for (int n = 0; n <= steps && ok; n += 10) {
        const PoseAtTime p = pose_at(run.pivot_track, log.t_s[k0 + std::size_t(n)], o.max_gap_s);
        ok = p.available && std::hypot(p.pose.x_m, p.pose.y_m) < limit;
        if (ok && n == 0) seg.start_pivot = p.pose;
      }
      for (int j = 1; j <= checkpoints && ok; ++j) {
        const int n = steps * j / checkpoints;
        const PoseAtTime p = pose_at(run.pivot_track, log.t_s[k0 + std::size_t(n)], o.max_gap_s);
        ok = p.available && std::hypot(p.pose.x_m, p.pose.y_m) < limit;
        seg.checkpoint_step.push_back(n);
        seg.checkpoint_pivot.push_back(p.pose);
      }
      if (!ok) continue;
      for (std::size_t k = k0 - std::size_t(warmup); k < k0 + std::size_t(steps); ++k)
        seg.commands.push_back({log.left_steps_s[k], log.right_steps_s[k]});
      out.push_back(std::move(seg));
    }
  }
  return out;
}

ceres::Solver::Options solver_options() {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = 100;
  o.function_tolerance = 1e-9;
  o.parameter_tolerance = 1e-9;
  o.num_threads = 1;
  o.logging_type = ceres::SILENT;
  return o;
}

// Standard errors of the single block `x` of `problem` (equilibrated pseudo-inverse of J^T J).
std::vector<double> standard_errors(ceres::Problem& problem, double* x, int n, double scale) {
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = {x};
  ceres::CRSMatrix jac;
  double cost = 0.0;
  problem.Evaluate(eo, &cost, nullptr, nullptr, &jac);
  Eigen::MatrixXd jtj = Eigen::MatrixXd::Zero(n, n);
  for (int row = 0; row < jac.num_rows; ++row)
    for (int a = jac.rows[std::size_t(row)]; a < jac.rows[std::size_t(row) + 1]; ++a)
      for (int b = jac.rows[std::size_t(row)]; b < jac.rows[std::size_t(row) + 1]; ++b)
        jtj(jac.cols[std::size_t(a)], jac.cols[std::size_t(b)]) +=
            jac.values[std::size_t(a)] * jac.values[std::size_t(b)];
  Eigen::VectorXd d(n);
  for (int k = 0; k < n; ++k) d(k) = jtj(k, k) > 0.0 ? 1.0 / std::sqrt(jtj(k, k)) : 0.0;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(d.asDiagonal() * jtj * d.asDiagonal());
  Eigen::VectorXd inv = eig.eigenvalues();
  const double largest = inv.maxCoeff();
  for (int k = 0; k < n; ++k) inv(k) = inv(k) > largest * 1e-13 ? 1.0 / inv(k) : 0.0;
  const Eigen::MatrixXd cov =
      d.asDiagonal() * (eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose()) *
      d.asDiagonal();
  std::vector<double> se(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) se[std::size_t(k)] = std::sqrt(std::max(0.0, cov(k, k)) * scale);
  return se;
}

/// Step 2: heading-change residuals on windows of constant equal commands.
struct NoiseEstimate {
  double sigma_steps_s = 0.0, sigma_se_steps_s = 0.0, tracking_heading_sd_rad = 0.0;
  int windows = 0;
};

// The heading changes over windows of `m` control steps of constant, equal (straight) commands
// held since `settle` steps before, with the robot inside the free radius less the margin at
// both ends, less the change the wheels' geometry x predicts for the commands (k_step: radians
// a step).
std::vector<double> straight_heading_errors(const std::vector<MotionRun>& runs, const double* x,
                                            double k_step, int settle, int m, double free_radius_m,
                                            const MotionFitOptions& o) {
  std::vector<double> e;
  for (const MotionRun& run : runs) {
    const OnboardLog& log = run.log;
    std::size_t k = 0;
    while (k + std::size_t(settle + m) < log.size()) {
      // Constant, equal commands from k over the settling time and the window.
      const std::size_t end = k + std::size_t(settle + m);
      bool constant = log.left_steps_s[k] == log.right_steps_s[k] && log.left_steps_s[k] != 0;
      std::size_t j = k;
      for (; constant && j < end; ++j)
        constant = log.left_steps_s[j] == log.left_steps_s[k] &&
                   log.right_steps_s[j] == log.right_steps_s[k];
      if (!constant || !steady_logging(log, k, end)) {
        k = std::max(j, k + 1);
        continue;
      }
      const std::size_t a = k + std::size_t(settle);
      const PoseAtTime p0 = pose_at(run.pivot_track, log.t_s[a], o.max_gap_s);
      const PoseAtTime p1 = pose_at(run.pivot_track, log.t_s[end], o.max_gap_s);
      const double limit = free_radius_m - o.wall_margin_m;
      if (p0.available && p1.available && std::hypot(p0.pose.x_m, p0.pose.y_m) < limit &&
          std::hypot(p1.pose.x_m, p1.pose.y_m) < limit) {
        const double c = log.left_steps_s[k] * k_step;
        const double predicted =
            (x[kRightRadius] - x[kLeftRadius]) * c / x[kSeparation] * m * kControlPeriodS;
        e.push_back(wrap_angle(p1.pose.theta_rad - p0.pose.theta_rad) - predicted);
      }
      k = end;  // windows do not overlap
    }
  }
  return e;
}

NoiseEstimate estimate_noise(const std::vector<MotionRun>& runs, const double* x,
                             const MotorCalibration& motor, double free_radius_m,
                             const MotionFitOptions& o, const std::string& origin) {
  const double k_step = 2.0 * M_PI / motor.steps_per_revolution;
  const double lag = std::max(0.0, x[kLag]);
  const int settle = int(std::ceil(5.0 * lag / kControlPeriodS));  // the lag has died out
  std::vector<double> length_s, variance;
  std::vector<int> counts;
  int total = 0;
  for (double window_s : o.noise_windows_s) {
    const int m = std::max(1, int(std::lround(window_s / kControlPeriodS)));
    const std::vector<double> e =
        straight_heading_errors(runs, x, k_step, settle, m, free_radius_m, o);
    if (e.size() < 10)
      throw InputError::in_file(
          origin, "too few stretches of straight driving to measure the wheel noise: " +
                      std::to_string(e.size()) + " windows of " + std::to_string(window_s) +
                      " s, at least 10 needed");
    double mean = 0.0;
    for (double v : e) mean += v;
    mean /= double(e.size());
    double var = 0.0;
    for (double v : e) var += (v - mean) * (v - mean);
    length_s.push_back(m * kControlPeriodS);
    variance.push_back(var / double(e.size() - 1));
    counts.push_back(int(e.size()));
    total += int(e.size());
  }
  // Weighted straight line var = v0 + s T (weights: windows / var^2, the variance of a variance).
  Eigen::MatrixXd a(length_s.size(), 2);
  Eigen::VectorXd b(length_s.size());
  for (std::size_t i = 0; i < length_s.size(); ++i) {
    const double w = std::sqrt(0.5 * (counts[i] - 1)) / variance[i];
    a(Eigen::Index(i), 0) = w;
    a(Eigen::Index(i), 1) = w * length_s[i];
    b(Eigen::Index(i)) = w * variance[i];
  }
  const Eigen::Vector2d line = a.colPivHouseholderQr().solve(b);
  const Eigen::Matrix2d cov = (a.transpose() * a).inverse();
  const double per_sigma2 = kControlPeriodS * k_step * k_step *
                            (x[kLeftRadius] * x[kLeftRadius] + x[kRightRadius] * x[kRightRadius]) /
                            (x[kSeparation] * x[kSeparation]);
  NoiseEstimate n;
  const double slope = std::max(0.0, line(1));
  n.sigma_steps_s = std::sqrt(slope / per_sigma2);
  // d sigma / d slope = 1 / (2 sigma per_sigma2)
  n.sigma_se_steps_s =
      n.sigma_steps_s > 0.0 ? std::sqrt(cov(1, 1)) / (2.0 * n.sigma_steps_s * per_sigma2) : 0.0;
  n.tracking_heading_sd_rad = std::sqrt(std::max(0.0, line(0)) / 2.0);
  n.windows = total;
  return n;
}

// The box of the fit's parameters: the geometry within 0.2 to 5 times the URDF's, the lag
// within 0 to 1 s, the pivot within 50 mm of the axle's middle.
struct MotionBounds {
  double lo[kParams];
  double hi[kParams];
};

MotionBounds motion_bounds(const RobotModel& nominal) {
  return {{0.2 * nominal.wheel_radius_m, 0.2 * nominal.wheel_radius_m,
           0.2 * nominal.wheel_separation_m, 0.0, -0.05, -0.05},
          {5.0 * nominal.wheel_radius_m, 5.0 * nominal.wheel_radius_m,
           5.0 * nominal.wheel_separation_m, 1.0, 0.05, 0.05}};
}

// A geometry or pivot at the edge of its box is not a fit: the tracking does not follow the
// log at all (a static rigid body gave wheels of 0.2 times their size, 5 times apart and the
// pivot 50 mm off). The lag may rest at 0. Throws InputError naming `origin`.
void check_off_the_bounds(const double* x, const MotionBounds& b, const std::string& origin) {
  const char* const kBoundedNames[] = {
      "left wheel radius", "right wheel radius", "wheel separation", "", "pivot x", "pivot y"};
  for (int k : {kLeftRadius, kRightRadius, kSeparation, kPivotX, kPivotY}) {
    const double margin = 1e-6 * (b.hi[k] - b.lo[k]);
    if (x[k] <= b.lo[k] + margin || x[k] >= b.hi[k] - margin) {
      std::ostringstream s;
      s << "the motion fit ran into the end of the range of the " << kBoundedNames[k] << " ("
        << x[k] << " m, range " << b.lo[k] << " to " << b.hi[k]
        << " m): the tracked body does not move as the logs command (the wrong --body, "
           "another run's log, or its wheels swapped?)";
      throw InputError::in_file(origin, s.str());
    }
  }
}

// The plain residuals (no robust loss) of the fitted parameters at every checkpoint: for the
// RMS figures and the error scale, and each run's heading residuals.
struct PlainResiduals {
  double sum_pos = 0.0, sum_head = 0.0, chi2 = 0.0;
  long n = 0;
  std::vector<double> run_sum_head;
  std::vector<long> run_n;
};

PlainResiduals plain_residuals(const std::vector<Segment>& segments, std::size_t runs,
                               const double* x, const MotorCalibration& motor,
                               const MotionFitOptions& o) {
  PlainResiduals p;
  p.run_sum_head.assign(runs, 0.0);
  p.run_n.assign(runs, 0);
  std::vector<Pose2> predicted;
  for (const Segment& seg : segments) {
    simulate(seg, x, motor, predicted);
    for (std::size_t j = 0; j < predicted.size(); ++j) {
      const double dx = predicted[j].x_m - seg.checkpoint_pivot[j].x_m;
      const double dy = predicted[j].y_m - seg.checkpoint_pivot[j].y_m;
      const double dh = wrap_angle(predicted[j].theta_rad - seg.checkpoint_pivot[j].theta_rad);
      p.sum_pos += dx * dx + dy * dy;
      p.sum_head += dh * dh;
      p.run_sum_head[seg.run] += dh * dh;
      ++p.run_n[seg.run];
      p.chi2 += (dx * dx + dy * dy) / (o.position_sd_m * o.position_sd_m) +
                dh * dh / (o.heading_sd_rad * o.heading_sd_rad);
      ++p.n;
    }
  }
  return p;
}

// Throws InputError naming a run's log when its commands explain the run's tracked heading
// worse than o.max_run_heading_rms_rad: the log is not that run's.
void check_each_log_drives_its_run(const std::vector<MotionRun>& runs, const PlainResiduals& p,
                                   const MotionFitOptions& o) {
  for (std::size_t r = 0; r < runs.size(); ++r) {
    if (p.run_n[r] == 0) continue;
    const double rms = std::sqrt(p.run_sum_head[r] / double(p.run_n[r]));
    if (rms > o.max_run_heading_rms_rad) {
      std::ostringstream s;
      s.precision(2);
      s << "does not drive " << runs[r].pivot_track.source
        << " (another run's log, or mirrored?): its commands explain the tracked heading only to "
        << rms << " rad RMS, against at most " << o.max_run_heading_rms_rad
        << " rad for a log of the same run";
      throw InputError::in_file(runs[r].log.source_file, s.str());
    }
  }
}

}  // namespace

void check_matching_logs(const RobotTrack& track, const OnboardLog& log) {
  const double t0 = std::max(track.t_s.front(), log.t_s.front());
  const double t1 = std::min(track.t_s.back(), log.t_s.back());
  const double longer =
      std::max(track.t_s.back() - track.t_s.front(), log.t_s.back() - log.t_s.front());
  if (std::abs(track.t_s.front() - log.t_s.front()) > 1.0 || !(t1 - t0 >= 0.9 * longer) ||
      !(longer > 0.0)) {
    std::ostringstream s;
    s << log.source_file << ": does not match " << track.source << ": the log spans "
      << log.t_s.front() << " to " << log.t_s.back() << " s, the tracking " << track.t_s.front()
      << " to " << track.t_s.back() << " s";
    throw InputError(s.str());
  }
}

MotionFit fit_motion(const std::vector<MotionRun>& runs, const RobotModel& nominal,
                     const MotorCalibration& motor, double free_radius_m, const MotionFitOptions& o,
                     const std::string& origin) {
  const std::vector<Segment> segments = make_segments(runs, free_radius_m, o);
  if (segments.size() < 20)
    throw InputError::in_file(origin,
                              "too few usable trajectory segments to fit the motion model: " +
                                  std::to_string(segments.size()) + ", at least 20 needed");
  double x[kParams] = {
      nominal.wheel_radius_m, nominal.wheel_radius_m, nominal.wheel_separation_m, 0.02, 0.0, 0.0};
  ceres::Problem problem;
  for (const Segment& seg : segments)
    problem.AddResidualBlock(
        new ceres::NumericDiffCostFunction<SegmentResidual, ceres::CENTRAL, 3 * kMaxCheckpoints,
                                           kParams>(
            new SegmentResidual{&seg, motor, o.position_sd_m, o.heading_sd_rad}),
        new ceres::HuberLoss(o.robust_scale), x);
  const MotionBounds bounds = motion_bounds(nominal);
  for (int k = 0; k < kParams; ++k) {
    problem.SetParameterLowerBound(x, k, bounds.lo[k]);
    problem.SetParameterUpperBound(x, k, bounds.hi[k]);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(), &problem, &summary);
  if (summary.termination_type != ceres::CONVERGENCE &&
      summary.termination_type != ceres::NO_CONVERGENCE)
    throw InputError::in_file(origin, "the motion fit failed: " + summary.message);
  check_off_the_bounds(x, bounds, origin);

  MotionFit fit;
  fit.converged = summary.termination_type == ceres::CONVERGENCE;
  fit.segments = int(segments.size());
  const PlainResiduals plain = plain_residuals(segments, runs.size(), x, motor, o);
  check_each_log_drives_its_run(runs, plain, o);
  fit.residual_rms_position_m = std::sqrt(plain.sum_pos / double(plain.n));
  fit.residual_rms_heading_rad = std::sqrt(plain.sum_head / double(plain.n));
  const double dof = double(3 * plain.n - kParams);
  // The residual scales are nominal: the errors are scaled by the residual variance found.
  const std::vector<double> se = standard_errors(problem, x, kParams, plain.chi2 / dof);

  fit.wheels = {true, x[kLeftRadius], x[kRightRadius], x[kSeparation]};
  fit.wheels_se = {true, se[kLeftRadius], se[kRightRadius], se[kSeparation]};
  fit.lag_time_constant_s = x[kLag];
  fit.lag_time_constant_se_s = se[kLag];
  fit.pivot = {x[kPivotX], x[kPivotY]};
  fit.pivot_se = {se[kPivotX], se[kPivotY]};

  const NoiseEstimate noise = estimate_noise(runs, x, motor, free_radius_m, o, origin);
  fit.wheel_speed_noise_steps_s = std::sqrt(3.0) * noise.sigma_steps_s;
  fit.wheel_speed_noise_se_steps_s = std::sqrt(3.0) * noise.sigma_se_steps_s;
  fit.tracking_heading_sd_rad = noise.tracking_heading_sd_rad;
  fit.noise_windows = noise.windows;
  return fit;
}

}  // namespace foresight
