#include "suite/bench_measure.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numeric>
#include <thread>

#include "foresight/core/checks.hpp"
#include "foresight/core/error.hpp"
#include "foresight/core/rng.hpp"
#include "foresight/detect/roc.hpp"
#include "foresight/predict/forecast_score.hpp"
#include "foresight/predict/prediction_over_time.hpp"
#include "foresight/predict/predictor.hpp"

namespace foresight {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::int64_t control_steps_of(double t_s) { return std::llround(t_s / kControlPeriodS); }

double cpu_s(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}
double process_cpu_s() { return cpu_s(CLOCK_PROCESS_CPUTIME_ID); }

/// CPU seconds per control step of one rollout of `steps` steps from `start` (the faster of two).
double pilot_cpu_s_per_step(const Simulator& simulator, const Pose2& start, std::uint64_t seed) {
  constexpr std::int64_t kSteps = 100;
  double best = INFINITY;
  for (std::uint64_t stream = 0; stream < 2; ++stream) {
    const double t0 = cpu_s(CLOCK_THREAD_CPUTIME_ID);
    simulator.rollout(start, kSteps, seed, stream, nullptr);
    best = std::min(best, cpu_s(CLOCK_THREAD_CPUTIME_ID) - t0);
  }
  return best / double(kSteps);
}

/// Control steps the detector simulates per rollout of a window over all long runs and periods.
std::int64_t detection_steps(const BenchData& data, const BenchSettings& settings) {
  std::int64_t steps = 0;
  for (double period : settings.detection_periods_s)
    for (const BenchRun& run : data.long_runs) {
      if (run.track.size() < 2) continue;
      const double span = run.track.t_s.back() - run.track.t_s.front();
      steps += std::int64_t(std::floor(span / period + 1e-9)) * control_steps_of(period);
    }
  return steps;
}

double mean_of(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
}

}  // namespace

void apply_spread(BenchSettings& st, const SpreadCalibration& spread) {
  if (!spread.present || !(spread.tracking_position_sd_m > 0.0)) return;
  st.position_noise_m = spread.tracking_position_sd_m;
  st.start_position_sd_m = spread.tracking_position_sd_m;
  st.start_heading_sd_rad = spread.tracking_heading_sd_rad;
  st.placed_position_sd_m = spread.placed_start_position_sd_m;
  st.placed_heading_sd_rad = spread.placed_start_heading_sd_rad;
}

void validate(const BenchSettings& s) {
  require_count("speed_samples", s.speed_samples, 1, 1000000);
  require_whole_steps("speed_horizon_s", s.speed_horizon_s, 3600.0);
  if (s.speed_threads.empty())
    throw FieldError("speed_threads", "must name at least one thread count");
  for (int t : s.speed_threads) require_count("speed_threads", t, 1, 1024);
  if (!(s.min_timing_s >= 0.0 && s.min_timing_s <= 600.0))
    throw FieldError("min_timing_s", "must be in [0, 600] s");
  require_count("accuracy_samples", s.accuracy_samples, 3, 1000000);
  require_count("detection_samples", s.detection_samples, 3, 1000000);
  for (double t : s.endpoint_times_s) require_whole_steps("endpoint_times_s", t, 3600.0);
  for (double p : s.detection_periods_s) require_whole_steps("detection_periods_s", p, 3600.0);
  require_count("smooth_windows", s.smooth_windows, 1, 1000);
  require_count("seeds", s.seeds, 1, 1000);
  require_non_negative("max_gap_s", s.max_gap_s, " of seconds");
  require_in_open_closed("position_noise_m", s.position_noise_m, 0.0, 1.0, "m");
  require_non_negative("start_position_sd_m", s.start_position_sd_m, " of metres");
  require_non_negative("start_heading_sd_rad", s.start_heading_sd_rad, " of radians");
  require_non_negative("placed_position_sd_m", s.placed_position_sd_m, " of metres");
  require_non_negative("placed_heading_sd_rad", s.placed_heading_sd_rad, " of radians");
  require_non_negative("level_budget_s", s.level_budget_s, " of seconds");
  require_non_negative("preset_budget_s", s.preset_budget_s, " of seconds");
  require_threads("accuracy_threads", s.accuracy_threads);
}

SpeedResult measure_speed(const Simulator& simulator, const Pose2& start, int samples,
                          double horizon_s, int threads, double min_timing_s, std::uint64_t seed) {
  const PredictionRequest request{start, horizon_s, samples, seed, threads};
  SpeedResult r;
  r.threads = resolve_threads(threads, samples);
  r.samples = samples;
  r.wall_s = INFINITY;
  double total_s = 0.0;
  std::int64_t steps = 0;
  while (r.repeats < 2 || (total_s < min_timing_s && r.repeats < 100000)) {
    const double cpu0 = process_cpu_s();
    const auto t0 = std::chrono::steady_clock::now();
    const Prediction p = predict(simulator, request);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = process_cpu_s() - cpu0;
    if (wall < r.wall_s) {
      r.wall_s = wall;
      r.cpu_s = cpu;
    }
    r.horizon_s = p.horizon_s;
    steps = p.control_steps;
    total_s += wall;
    ++r.repeats;
  }
  const double robot_steps = double(samples) * double(steps);
  r.rollouts_per_s = double(samples) / r.wall_s;
  r.realtime_factor = double(samples) * r.horizon_s / r.wall_s;
  r.ns_per_robot_step = 1e9 * r.wall_s / robot_steps;
  r.cpu_ns_per_robot_step = 1e9 * r.cpu_s / robot_steps;
  return r;
}

Pose2 repeats_start(const BenchData& data, double max_gap_s) {
  double x = 0.0, y = 0.0, c = 0.0, s = 0.0;
  int n = 0;
  for (const BenchRun& run : data.repeats) {
    const PoseAtTime p = pose_at(run.track, 0.0, max_gap_s);
    if (!p.available) continue;
    x += p.pose.x_m;
    y += p.pose.y_m;
    c += std::cos(p.pose.theta_rad);
    s += std::sin(p.pose.theta_rad);
    ++n;
  }
  if (n == 0)
    throw InputError::in_file(data.directory, "no repeat is tracked at t = 0 s: no start pose");
  return {x / n, y / n, std::atan2(s, c)};
}

std::vector<EndpointAccuracy> measure_endpoints(const Simulator& simulator, const BenchData& data,
                                                const BenchSettings& settings) {
  std::vector<EndpointAccuracy> out;
  if (data.repeats.empty() || settings.endpoint_times_s.empty()) return out;
  std::int64_t step = 0, last = 0;
  for (double t : settings.endpoint_times_s) {
    step = std::gcd(step, control_steps_of(t));
    last = std::max(last, control_steps_of(t));
  }
  PredictionRequest request{repeats_start(data, settings.max_gap_s), double(last) * kControlPeriodS,
                            settings.accuracy_samples, settings.seed, settings.accuracy_threads};
  request.start_position_sd_m = settings.placed_position_sd_m;
  request.start_heading_sd_rad = settings.placed_heading_sd_rad;
  request.start_moving = true;  // as the repeats verb: the runs drive from their first frame
  const PredictionOverTime p =
      predict_over_time(simulator, request, double(step) * kControlPeriodS);
  for (double t : settings.endpoint_times_s) {
    EndpointAccuracy a;
    a.time_s = t;
    const std::size_t k = std::size_t(control_steps_of(t) / step);
    a.predicted_mean_m = p.mean_m[k];
    a.predicted_cov_m2 = p.cov_m2[k];
    std::vector<ForecastScore> scores;
    for (std::size_t r = 0; r < data.repeats.size(); ++r) {
      const RobotTrack& track = data.repeats[r].track;
      const PoseAtTime at0 = pose_at(track, 0.0, settings.max_gap_s);
      const PoseAtTime at = pose_at(track, t, settings.max_gap_s);
      if (!at0.available || !at.available) continue;
      a.observed_mean_m[0] += at.pose.x_m;
      a.observed_mean_m[1] += at.pose.y_m;
      scores.push_back(score_forecast(p.poses[k], {at.pose.x_m, at.pose.y_m},
                                      settings.position_noise_m,
                                      Rng(settings.seed, r * p.times_s.size() + k).next()));
      ++a.observed_runs;
    }
    if (a.observed_runs == 0) continue;
    a.observed_mean_m[0] /= a.observed_runs;
    a.observed_mean_m[1] /= a.observed_runs;
    a.error_m = std::hypot(a.predicted_mean_m[0] - a.observed_mean_m[0],
                           a.predicted_mean_m[1] - a.observed_mean_m[1]);
    const ForecastSummary f = summarise_forecasts(scores);
    a.log_likelihood = f.mean_log_score;
    a.coverage = f.coverage;
    a.energy_score_m = f.mean_energy_score_m;
    out.push_back(a);
  }
  return out;
}

std::vector<DetectionAccuracy> measure_detection(const Simulator& simulator, const BenchData& data,
                                                 const BenchSettings& settings) {
  DetectorSettings ds;
  ds.samples = settings.detection_samples;
  ds.smooth_windows = settings.smooth_windows;
  ds.score = settings.detection_score;
  ds.start_position_sd_m = settings.start_position_sd_m;
  ds.start_heading_sd_rad = settings.start_heading_sd_rad;
  ds.max_gap_s = settings.max_gap_s;
  ds.position_noise_m = settings.position_noise_m;
  ds.seed = settings.seed;
  ds.threads = settings.accuracy_threads;
  std::vector<DetectionAccuracy> out;
  for (double period : settings.detection_periods_s) {
    // A run shorter than one period has no window: it says nothing about this period.
    std::vector<LabelledTrack> runs;
    for (const BenchRun& run : data.long_runs)
      if (run.track.size() >= 2 && run.track.t_s.back() - run.track.t_s.front() >= period)
        runs.push_back(run);
    ds.threshold = default_threshold(settings.detection_score, period);
    const PeriodRoc roc = roc_for_period(simulator, runs, ds, period);
    DetectionAccuracy a;
    a.period_s = period;
    const RocCurve& curve = roc.curves[static_cast<int>(settings.detection_score)];
    a.positives = curve.positives;
    a.negatives = curve.negatives;
    a.available = roc.available;
    a.reason = roc.reason;
    a.auc = curve.auc;
    a.tpr_at_zero_fpr = curve.tpr_at_zero_fpr;
    out.push_back(a);
  }
  return out;
}

const SpeedResult* LevelResult::speed_on(int threads) const {
  for (const SpeedResult& s : speed)
    if (s.threads == threads) return &s;
  return nullptr;
}

const EndpointAccuracy* SeedAccuracy::endpoint_at(double time_s) const {
  for (const EndpointAccuracy& e : endpoints)
    if (std::abs(e.time_s - time_s) < 1e-9) return &e;
  return nullptr;
}

const DetectionAccuracy* SeedAccuracy::detection_at(double period_s) const {
  for (const DetectionAccuracy& d : detection)
    if (d.available && std::abs(d.period_s - period_s) < 1e-9) return &d;
  return nullptr;
}

namespace {

/// The mean of `get` over the endpoints (NaN when there are none).
template <typename Get>
double mean_over(const std::vector<EndpointAccuracy>& endpoints, Get get) {
  std::vector<double> v;
  for (const EndpointAccuracy& e : endpoints) v.push_back(get(e));
  return mean_of(v);
}

}  // namespace

double SeedAccuracy::endpoint_error_m() const {
  return mean_over(endpoints, [](const EndpointAccuracy& e) { return e.error_m; });
}

double SeedAccuracy::log_likelihood() const {
  return mean_over(endpoints, [](const EndpointAccuracy& e) { return e.log_likelihood; });
}

double SeedAccuracy::coverage(int level) const {
  return mean_over(
      endpoints, [level](const EndpointAccuracy& e) { return e.coverage.at(std::size_t(level)); });
}

double SeedAccuracy::energy_score_m() const {
  return mean_over(endpoints, [](const EndpointAccuracy& e) { return e.energy_score_m; });
}

double SeedAccuracy::auc() const {
  std::vector<double> v;
  for (const DetectionAccuracy& d : detection)
    if (d.available) v.push_back(d.auc);
  return mean_of(v);
}

SeedInterval LevelResult::endpoint_error_m() const {
  return across_seeds([](const SeedAccuracy& s) { return s.endpoint_error_m(); }, kNonNegative);
}

SeedInterval LevelResult::log_likelihood() const {
  return across_seeds([](const SeedAccuracy& s) { return s.log_likelihood(); }, kAnyValue);
}

SeedInterval LevelResult::coverage(int level) const {
  return across_seeds([level](const SeedAccuracy& s) { return s.coverage(level); }, kShare);
}

SeedInterval LevelResult::energy_score_m() const {
  return across_seeds([](const SeedAccuracy& s) { return s.energy_score_m(); }, kNonNegative);
}

SeedInterval LevelResult::auc() const {
  return across_seeds([](const SeedAccuracy& s) { return s.auc(); }, kShare);
}

double LevelResult::speedup(int threads) const {
  const SpeedResult* one = speed_on(1);
  const SpeedResult* many = speed_on(threads);
  if (one == nullptr || many == nullptr) return kNaN;
  return one->wall_s / many->wall_s;
}

LevelResult unavailable_level(const BenchLevel& level, const std::string& reason) {
  LevelResult r;
  r.name = level.name;
  r.axis = level.axis;
  r.fidelity = level.fidelity;
  r.available = false;
  r.unavailable_reason = reason;
  return r;
}

LevelWork plan_level_work(const BenchSettings& settings, double budget_s, double cpu_s_per_step,
                          std::int64_t long_run_steps) {
  LevelWork w;
  w.pilot_cpu_ns_per_robot_step = 1e9 * cpu_s_per_step;
  w.speed_samples = settings.speed_samples;
  w.accuracy_samples = settings.accuracy_samples;
  w.detection_samples =
      settings.measure_detection && long_run_steps > 0 ? settings.detection_samples : 0;
  const double budget = budget_s;
  if (!(budget > 0.0) || !(cpu_s_per_step > 0.0)) return w;
  int max_threads = 1;
  for (int t : settings.speed_threads) max_threads = std::max(max_threads, t);
  // Each speed measurement runs at least twice; a rollout costs steps * cpu_s_per_step.
  const double speed_rollout_s = 2.0 * double(settings.speed_threads.size()) *
                                 double(control_steps_of(settings.speed_horizon_s)) *
                                 cpu_s_per_step;
  const double fit_speed = std::floor(0.25 * budget / speed_rollout_s);
  w.speed_samples = int(std::clamp(fit_speed, double(std::min(max_threads, settings.speed_samples)),
                                   double(settings.speed_samples)));
  double last_time = 0.0;
  for (double t : settings.endpoint_times_s) last_time = std::max(last_time, t);
  const double fit_accuracy =
      std::floor(0.25 * budget / (double(control_steps_of(last_time)) * cpu_s_per_step));
  w.accuracy_samples = int(std::clamp(fit_accuracy, double(std::min(10, settings.accuracy_samples)),
                                      double(settings.accuracy_samples)));
  if (w.detection_samples > 0) {
    const double fit_detection =
        std::floor(0.5 * budget / (double(long_run_steps) * cpu_s_per_step));
    if (fit_detection < 3.0) {
      char note[200];
      std::snprintf(note, sizeof note,
                    "skipped: 3 rollouts a window (the fewest that give a spread) would take about "
                    "%.0f s of CPU, over this level's "
                    "budget of %.0f s (raise --level-budget or --preset-budget; 0: no limit)",
                    3.0 * double(long_run_steps) * cpu_s_per_step, budget);
      w.detection_samples = 0;
      w.detection_note = note;
    } else {
      w.detection_samples =
          int(std::min(double(settings.detection_samples), std::max(3.0, fit_detection)));
    }
  }
  return w;
}

LevelResult measure_level(const BenchLevel& level, const Simulator& simulator,
                          const BenchData& data, const BenchSettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  LevelResult r;
  r.name = level.name;
  r.axis = level.axis;
  r.fidelity = level.fidelity;
  const Pose2 start =
      data.repeats.empty() ? Pose2{0.0, 0.0, 0.0} : repeats_start(data, settings.max_gap_s);
  simulator.check_start(start);
  const bool headline = level.axis == "preset" || level.axis == "peer";
  r.work = plan_level_work(settings, headline ? settings.preset_budget_s : settings.level_budget_s,
                           pilot_cpu_s_per_step(simulator, start, settings.seed),
                           detection_steps(data, settings));
  BenchSettings planned = settings;
  planned.accuracy_samples = r.work.accuracy_samples;
  planned.detection_samples = std::max(1, r.work.detection_samples);
  for (int threads : settings.speed_threads)
    r.speed.push_back(measure_speed(simulator, start, r.work.speed_samples,
                                    settings.speed_horizon_s, threads, settings.min_timing_s,
                                    settings.seed));
  for (int k = 0; k < settings.seeds; ++k) {
    BenchSettings seeded = planned;
    seeded.seed = settings.seed + std::uint64_t(k);
    SeedAccuracy a;
    a.seed = seeded.seed;
    a.endpoints = measure_endpoints(simulator, data, seeded);
    if (r.work.detection_samples > 0) {
      a.detection = measure_detection(simulator, data, seeded);
    } else if (settings.measure_detection) {
      for (double period : settings.detection_periods_s) {
        DetectionAccuracy d;
        d.period_s = period;
        d.reason = data.long_runs.empty() ? "no long runs in the data" : r.work.detection_note;
        a.detection.push_back(d);
      }
    }
    r.seeds.push_back(std::move(a));
  }
  r.measure_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::vector<ScalingPoint> measure_scaling(const Simulator& simulator, const Pose2& start,
                                          const BenchSettings& settings) {
  std::vector<ScalingPoint> points;
  const auto add = [&](const char* parameter, double value, int samples, double horizon_s,
                       int threads) {
    points.push_back({parameter, value,
                      measure_speed(simulator, start, samples, horizon_s, threads,
                                    settings.min_timing_s, settings.seed)});
  };
  for (int samples : {1, 10, 100, 1000})
    add("samples", samples, samples, settings.speed_horizon_s, 1);
  for (double horizon : {1.0, 5.0, 10.0, 20.0})
    add("horizon_s", horizon, settings.speed_samples, horizon, 1);
  for (int threads : settings.speed_threads)
    add("threads", threads, settings.speed_samples, settings.speed_horizon_s, threads);
  return points;
}

}  // namespace foresight
