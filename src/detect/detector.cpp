// The run-time fault detector (see foresight/detect/detector.hpp).
#include "foresight/detect/detector.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include "foresight/control/controller.hpp"
#include "foresight/core/checks.hpp"
#include "foresight/core/error.hpp"
#include "foresight/core/rng.hpp"
#include "foresight/predict/forecast_score.hpp"
#include "foresight/predict/predictor.hpp"

namespace foresight {
namespace {

/// p-values are kept above this (a surprise of at most 300 decades), so that the surprise of
/// an observation far beyond every rollout is finite.
constexpr double kSmallestPValue = 1e-300;
/// XORed into a window's seed for the observation noise its p-value draws.
constexpr std::uint64_t kObservationSeedMask = 0x6F62736572766564ULL;  // "observed"

/// Slack on the last window's end, so that a run of exactly k periods has k windows although
/// its times are rounded to the microsecond.
constexpr double kEndToleranceS = 1e-6;

/// Predicts window `w` (its t0, t1 and index set) and fills its scores, or marks it skipped.
void predict_window(const Simulator& simulator, const RobotTrack& track,
                    const DetectorSettings& settings, DetectionWindow& w) {
  const PoseAtTime start = pose_at(track, w.t0_s, settings.max_gap_s);
  const PoseAtTime end = pose_at(track, w.t1_s, settings.max_gap_s);
  if (!start.available || !end.available) {
    w.skipped = true;
    w.skip_reason = !start.available
                        ? "no pose at t0 = " + number_text(w.t0_s) + " s: " + start.reason
                        : "no pose at t1 = " + number_text(w.t1_s) + " s: " + end.reason;
    return;
  }
  w.start = start.pose;
  w.observed = end.pose;
  try {
    simulator.check_start(w.start);
  } catch (const InputError& e) {
    w.skipped = true;
    w.skip_reason = std::string("the model refuses the start pose: ") + e.what();
    return;
  }
  PredictionRequest request{w.start, settings.period_s, settings.samples, w.seed, settings.threads};
  request.start_position_sd_m = settings.start_position_sd_m;
  request.start_heading_sd_rad = settings.start_heading_sd_rad;
  request.start_moving = true;  // tracked during a run: already driving
  Prediction p = predict(simulator, request);
  w.predicted_mean_m = p.mean_m;
  w.predicted_cov_m2 = p.cov_m2;
  const std::array<double, 2> o{w.observed.x_m, w.observed.y_m};
  // The observation noise drawn for the p-value from the window's seed, apart from its rollouts.
  const ForecastScore f =
      score_forecast(p.endpoints, o, settings.position_noise_m, w.seed ^ kObservationSeedMask);
  w.predicted_median_m = median_position(p.endpoints);
  w.distance_m = std::hypot(o[0] - w.predicted_median_m[0], o[1] - w.predicted_median_m[1]);
  w.endpoints = std::move(p.endpoints);
  w.mahalanobis = f.mahalanobis;
  w.p_value = f.p_value;
  w.surprise = -std::log10(std::max(f.p_value, kSmallestPValue));
  w.log_score = f.log_score;
  w.energy_score_m = f.energy_score_m;
}

}  // namespace

std::string to_string(DetectionScore score) {
  switch (score) {
    case DetectionScore::distance:
      return "distance";
    case DetectionScore::smoothed:
      return "smoothed";
    case DetectionScore::mahalanobis:
      return "mahalanobis";
    case DetectionScore::surprise:
      return "surprise";
  }
  return "distance";
}

DetectionScore parse_detection_score(const std::string& t) {
  for (const DetectionScore s : kDetectionScores)
    if (t == to_string(s)) return s;
  throw FieldError("score", "must be distance, smoothed, mahalanobis or surprise, got '" + t + "'");
}

bool score_in_metres(DetectionScore score) {
  return score == DetectionScore::distance || score == DetectionScore::smoothed;
}

double surprise_threshold(double rate_per_h, double period_s) {
  if (!std::isfinite(rate_per_h) || !(rate_per_h > 0.0))
    throw FieldError("false_alarm_rate_per_h", "must be a positive finite number per hour");
  const double alpha = rate_per_h * period_s / 3600.0;
  if (!(alpha < 1.0)) {
    throw FieldError("false_alarm_rate_per_h", "must be below one alarm per window (" +
                                                   number_text(3600.0 / period_s) + " per hour)");
  }
  return -std::log10(alpha);
}

double default_threshold(DetectionScore score, double period_s) {
  switch (score) {
    case DetectionScore::distance:
      return kDefaultDistanceThresholdM;
    case DetectionScore::smoothed:
      return kDefaultSmoothedThresholdM;
    case DetectionScore::mahalanobis:
      return kDefaultMahalanobisThreshold;
    case DetectionScore::surprise:
      return surprise_threshold(kDefaultFalseAlarmRatePerH, period_s);
  }
  return kDefaultDistanceThresholdM;
}

bool fixed_threshold(DetectionScore score) { return score != DetectionScore::surprise; }

void require_common_scoring(double threshold, double max_gap_s, double position_noise_m,
                            int threads) {
  require_non_negative("threshold", threshold, "");
  require_non_negative("max_gap_s", max_gap_s, " of seconds");
  require_in_open_closed("position_noise_m", position_noise_m, 0.0, 1.0, "m");
  require_threads("threads", threads);
}

void validate(const DetectorSettings& s) {
  require_whole_steps("period_s", s.period_s, 3600.0);
  require_count("samples", s.samples, 3, 1000000);
  if (!(s.start_position_sd_m >= 0.0 && s.start_position_sd_m <= 0.1))
    throw FieldError("start_position_sd_m", "must be in [0, 0.1] m");
  if (!(s.start_heading_sd_rad >= 0.0 && s.start_heading_sd_rad <= M_PI))
    throw FieldError("start_heading_sd_rad", "must be in [0, pi] rad");
  if (s.smooth_windows < 1 || s.smooth_windows > 1000)
    throw FieldError("smooth_windows", "must be in [1, 1000] windows");
  if (s.start_s) require_finite("start_s", *s.start_s);
  require_common_scoring(s.threshold, s.max_gap_s, s.position_noise_m, s.threads);
}

std::uint64_t window_seed(std::uint64_t seed, int index) {
  Rng rng(seed, static_cast<std::uint64_t>(index));
  return rng.next();
}

double mahalanobis_distance(const std::array<double, 2>& o, const std::array<double, 2>& mu,
                            const std::array<std::array<double, 2>, 2>& cov, double sigma) {
  const double s2 = sigma * sigma;
  const double a = cov[0][0] + s2, b = 0.5 * (cov[0][1] + cov[1][0]), d = cov[1][1] + s2;
  const double det = a * d - b * b;
  const double dx = o[0] - mu[0], dy = o[1] - mu[1];
  // (S + s2 I)^-1 = [d -b; -b a] / det; det > 0 since S is positive semi-definite and s2 > 0.
  const double q = (d * dx * dx - 2.0 * b * dx * dy + a * dy * dy) / det;
  return std::sqrt(std::max(0.0, q));
}

double window_score(const DetectionWindow& w, DetectionScore score) {
  switch (score) {
    case DetectionScore::distance:
      return w.distance_m;
    case DetectionScore::smoothed:
      return w.smoothed_m;
    case DetectionScore::mahalanobis:
      return w.mahalanobis;
    case DetectionScore::surprise:
      return w.surprise;
  }
  return w.distance_m;
}

void rescore(DetectionRun& run, int smooth_windows, DetectionScore score, double threshold) {
  run.settings.smooth_windows = smooth_windows;
  run.settings.score = score;
  run.settings.threshold = threshold;
  run.first_alarm_s.reset();
  std::vector<DetectionWindow>& ws = run.windows;
  for (std::size_t i = 0; i < ws.size(); ++i) {
    DetectionWindow& w = ws[i];
    w.fault = false;
    if (w.skipped) continue;
    double sum = 0.0;
    int n = 0;
    const std::size_t first = i + 1 >= std::size_t(smooth_windows) ? i + 1 - smooth_windows : 0;
    for (std::size_t j = first; j <= i; ++j) {
      if (ws[j].skipped) continue;
      sum += ws[j].distance_m;
      ++n;
    }
    w.smoothed_m = sum / double(n);
    w.score = window_score(w, score);
    w.fault = w.score >= threshold;
    if (w.fault && !run.first_alarm_s) run.first_alarm_s = w.t1_s;
  }
}

namespace {

/// Frames read between two prunings of the frames before the current window.
constexpr std::size_t kPruneEvery = 4096;

/// Removes the frames of `buffer` that no pose_at(buffer, t, ...) with t >= `from_s` needs: all
/// but the last frame that lies before from_s (beyond the time tolerance).
void drop_frames_before(RobotTrack& buffer, double from_s) {
  const double before = from_s - 2.0 * kEndToleranceS;
  const auto first_needed =
      std::lower_bound(buffer.t_s.begin(), buffer.t_s.end(), before);  // first frame >= before
  const std::size_t keep_from =
      first_needed == buffer.t_s.begin() ? 0 : std::size_t(first_needed - buffer.t_s.begin()) - 1;
  if (keep_from == 0) return;
  buffer.t_s.erase(buffer.t_s.begin(), buffer.t_s.begin() + std::ptrdiff_t(keep_from));
  buffer.pose.erase(buffer.pose.begin(), buffer.pose.begin() + std::ptrdiff_t(keep_from));
}

}  // namespace

DetectionRun detect(const Simulator& simulator, TrackStream& stream,
                    const DetectorSettings& settings, const DetectionObserver& observer) {
  validate(settings);
  // The frames from just before the current window's start to just after its end: pose_at on
  // them gives what it gives on the whole run, since it looks only at the frames around t.
  RobotTrack buffer;
  buffer.source = stream.source();
  TrackingNoiseEstimator noise;
  bool ended = false;
  std::size_t since_prune = 0;
  const auto read_frame = [&] {
    double t_s = 0.0;
    Pose2 pose;
    if (!stream.next(t_s, pose)) {
      ended = true;
      return;
    }
    buffer.t_s.push_back(t_s);
    buffer.pose.push_back(pose);
    noise.add(t_s, pose);
    ++since_prune;
    if (observer.on_frame) observer.on_frame(t_s, pose);
  };
  while (!ended && buffer.size() < 2) read_frame();
  if (buffer.size() < 2)
    throw InputError::in_file(stream.source(), "the run holds fewer than two frames");

  const double start = settings.start_s ? *settings.start_s : buffer.t_s.front();
  DetectionRun run;
  run.source = stream.source();
  run.settings = settings;
  run.horizon_s = double(std::llround(settings.period_s / kControlPeriodS)) * kControlPeriodS;
  for (int i = 0;; ++i) {
    DetectionWindow w;
    w.index = i;
    // Times as start + i P (not by accumulation), so that window i is the same in every run.
    w.t0_s = start + double(i) * settings.period_s;
    w.t1_s = w.t0_s + settings.period_s;
    // Read up to the first frame after t1, so that the frames around t1 are all there.
    while (!ended && buffer.t_s.back() <= w.t1_s + kEndToleranceS) {
      read_frame();
      if (since_prune >= kPruneEvery) {
        drop_frames_before(buffer, w.t0_s);
        since_prune = 0;
      }
    }
    if (w.t1_s > buffer.t_s.back() + kEndToleranceS) break;  // the run ends before t1
    w.seed = window_seed(settings.seed, i);
    predict_window(simulator, buffer, settings, w);
    if (!settings.keep_endpoints) w.endpoints = std::vector<Pose2>();
    run.windows.push_back(std::move(w));
    if (observer.on_window) observer.on_window(run.windows.back(), stream.fraction_read());
    drop_frames_before(buffer, start + double(i + 1) * settings.period_s);
  }
  run.tracking_noise = noise.estimate();
  if (run.windows.empty()) {
    // Every frame has been read (the loop stops only at the end of the run).
    throw InputError::in_file(stream.source(), "the run (tracked from " + number_text(start) +
                                                   " to " + number_text(buffer.t_s.back()) +
                                                   " s) is shorter than one " +
                                                   number_text(settings.period_s) + " s period");
  }
  const auto evaluated = std::find_if(run.windows.begin(), run.windows.end(),
                                      [](const DetectionWindow& w) { return !w.skipped; });
  if (evaluated == run.windows.end()) {
    throw InputError::in_file(
        stream.source(), "no window could be evaluated (all " + std::to_string(run.windows.size()) +
                             " skipped; the first: " + run.windows.front().skip_reason + ")");
  }
  rescore(run, settings.smooth_windows, settings.score, settings.threshold);
  return run;
}

DetectionRun detect(const Simulator& simulator, const RobotTrack& track,
                    const DetectorSettings& settings) {
  const std::unique_ptr<TrackStream> stream = stream_of(track);
  return detect(simulator, *stream, settings);
}

}  // namespace foresight
