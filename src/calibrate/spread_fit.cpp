// Fitting the process noise to recorded runs (see foresight/calibrate/spread_fit.hpp).
#include "foresight/calibrate/spread_fit.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "core/checks.hpp"
#include "core/rng.hpp"
#include "foresight/core/error.hpp"
#include "foresight/predict/predictor.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "foresight/track/tracked_pose.hpp"

namespace foresight {
namespace {

/// Slack on a window's end, for times rounded to the microsecond.
constexpr double kEndToleranceS = 1e-6;

/// Candidate values of each standard deviation on the grid, as fractions of its bound.
constexpr double kGridFractions[] = {0.0, 0.05, 0.1, 0.2, 0.4, 0.7, 1.0};
/// Golden-section iterations per axis and rounds over both axes.
constexpr int kGoldenIterations = 8;
constexpr int kRounds = 2;

}  // namespace

std::vector<SpreadWindow> healthy_windows(const std::vector<LabelledTrack>& runs,
                                          const std::vector<double>& periods_s, double max_gap_s) {
  require_max_gap(max_gap_s);
  std::vector<SpreadWindow> out;
  for (const double period : periods_s) {
    require_whole_steps("periods_s", period, 3600.0);
    for (const LabelledTrack& run : runs) {
      const RobotTrack& t = run.track;
      if (t.size() < 2) continue;
      for (int i = 0;; ++i) {
        const double t0 = t.t_s.front() + double(i) * period, t1 = t0 + period;
        if (t1 > t.t_s.back() + kEndToleranceS) break;
        if (run.onset_s && t1 > *run.onset_s) break;
        const PoseAtTime a = pose_at(t, t0, max_gap_s), b = pose_at(t, t1, max_gap_s);
        if (!a.available || !b.available) continue;
        out.push_back({t.source, t0, period, a.pose, {b.pose.x_m, b.pose.y_m}});
      }
    }
  }
  return out;
}

SpreadEvaluation evaluate_spread(const Scene& scene, const ProcessNoise& noise,
                                 const std::vector<SpreadWindow>& windows,
                                 const SpreadSettings& settings) {
  Scene trial = scene;
  trial.calibration.spread.process[scene.fidelity.preset] = noise;
  const auto simulator = make_simulator(trial);
  SpreadEvaluation e;
  e.noise = noise;
  for (std::size_t k = 0; k < windows.size(); ++k) {
    const SpreadWindow& w = windows[k];
    // Each window its own seed, as the detector's windows have.
    const std::uint64_t seed = Rng(settings.seed, k).next();
    PredictionRequest request{w.start, w.horizon_s, settings.samples, seed, settings.threads};
    request.start_position_sd_m = settings.start_position_sd_m;
    request.start_heading_sd_rad = settings.start_heading_sd_rad;
    request.start_moving = true;  // tracked during a run: already driving
    const Prediction p = predict(*simulator, request);
    e.scores.push_back(score_forecast(p.endpoints, w.observed_m, settings.observation_sd_m, seed));
  }
  e.summary = summarise_forecasts(e.scores);
  e.mean_log_score = e.summary.mean_log_score;
  return e;
}

SpreadFit fit_spread(const Scene& scene, const std::vector<SpreadWindow>& windows,
                     const SpreadSettings& settings, const std::string& origin) {
  // The bounds a calibration file holds them to (load_calibration), so that what is written
  // loads again.
  if (!(settings.wheel_gain_time_s >= 0.0 && settings.wheel_gain_time_s <= 3600.0))
    throw FieldError("wheel_gain_time_s", "must be in [0, 3600] s");
  if (!(settings.tail_dof >= 0.0 && settings.tail_dof <= 30.0))
    throw FieldError("tail_dof", "must be in [0, 30]");
  if (windows.size() < 10) {
    throw InputError::in_file(origin,
                              "the spread needs at least 10 healthy windows to fit, found " +
                                  std::to_string(windows.size()));
  }
  SpreadFit fit;
  const auto trial = [&](ProcessNoise n) {
    n.wheel_gain_time_s = settings.wheel_gain_time_s;
    n.tail_dof = settings.tail_dof;
    SpreadEvaluation e = evaluate_spread(scene, n, windows, settings);
    if (fit.tried.empty() || e.mean_log_score > fit.best.mean_log_score) fit.best = e;
    e.scores.clear();
    fit.tried.push_back(e);
    return e.mean_log_score;
  };
  for (const double fw : kGridFractions) {
    for (const double fi : kGridFractions)
      trial({fw * settings.max_wheel_gain_sd, fi * settings.max_ir_gain_sd});
  }
  // Refine along each axis between the grid neighbours of the best.
  const auto bracket = [](double best, double bound) {
    double lo = 0.0, hi = bound;
    for (const double f : kGridFractions) {
      if (f * bound < best) lo = std::max(lo, f * bound);
      if (f * bound > best) hi = std::min(hi, f * bound);
    }
    return std::array<double, 2>{lo, hi};
  };
  const double golden = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int round = 0; round < kRounds; ++round) {
    for (int axis = 0; axis < 2; ++axis) {
      ProcessNoise n = fit.best.noise;
      double& v = axis == 0 ? n.wheel_gain_sd : n.ir_gain_sd;
      auto [lo, hi] = bracket(v, axis == 0 ? settings.max_wheel_gain_sd : settings.max_ir_gain_sd);
      for (int it = 0; it < kGoldenIterations; ++it) {
        const double a = hi - golden * (hi - lo), b = lo + golden * (hi - lo);
        v = a;
        const double fa = trial(n);
        v = b;
        const double fb = trial(n);
        if (fa > fb) {
          hi = b;
        } else {
          lo = a;
        }
      }
    }
  }
  return fit;
}

SpreadTailFit fit_spread_and_tail(const Scene& scene, const std::vector<SpreadWindow>& windows,
                                  const SpreadSettings& settings,
                                  const std::vector<double>& tail_dofs, const std::string& origin) {
  if (tail_dofs.empty()) throw FieldError("tail_dof", "needs at least one candidate");
  SpreadTailFit out;
  for (const double dof : tail_dofs) {
    SpreadSettings s = settings;
    s.tail_dof = dof;
    SpreadFit fit = fit_spread(scene, windows, s, origin);
    TailTrial trial{dof, fit.best};
    trial.best.scores.clear();
    const bool better = out.tails.empty() || fit.best.summary.p_value_cramer_von_mises <
                                                 out.fit.best.summary.p_value_cramer_von_mises;
    out.tails.push_back(std::move(trial));
    if (better) out.fit = std::move(fit);
  }
  return out;
}

SpreadSettings spread_settings(const SpreadCalibration& spread, int samples, std::uint64_t seed,
                               int threads) {
  SpreadSettings s;
  s.samples = samples;
  s.seed = seed;
  s.threads = threads;
  s.start_position_sd_m = spread.tracking_position_sd_m;
  s.start_heading_sd_rad = spread.tracking_heading_sd_rad;
  s.observation_sd_m = spread.tracking_position_sd_m;
  return s;
}

std::array<double, 2> placed_start_spread(const std::vector<Pose2>& starts,
                                          double tracking_position_sd_m,
                                          double tracking_heading_sd_rad,
                                          const std::string& origin) {
  if (starts.size() < 3) {
    throw InputError::in_file(origin, "a placed start's spread needs at least 3 runs, found " +
                                          std::to_string(starts.size()));
  }
  const double n = double(starts.size());
  double mx = 0.0, my = 0.0, c = 0.0, s = 0.0;
  for (const Pose2& p : starts)
    mx += p.x_m, my += p.y_m, c += std::cos(p.theta_rad), s += std::sin(p.theta_rad);
  mx /= n, my /= n;
  const double mean_heading = std::atan2(s, c);
  double vp = 0.0, vh = 0.0;
  for (const Pose2& p : starts) {
    vp += 0.5 * ((p.x_m - mx) * (p.x_m - mx) + (p.y_m - my) * (p.y_m - my));
    const double dh = wrap_angle(p.theta_rad - mean_heading);
    vh += dh * dh;
  }
  vp /= n - 1.0, vh /= n - 1.0;
  return {std::sqrt(std::max(0.0, vp - tracking_position_sd_m * tracking_position_sd_m)),
          std::sqrt(std::max(0.0, vh - tracking_heading_sd_rad * tracking_heading_sd_rad))};
}

}  // namespace foresight
