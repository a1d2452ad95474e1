// The run-time fault detector (see foresight/detect/detector.hpp).
#include "foresight/detect/detector.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>

#include "core/cancel.hpp"
#include "core/checks.hpp"
#include "core/rng.hpp"
#include "detect/live_detector.hpp"
#include "foresight/control/controller.hpp"
#include "foresight/core/error.hpp"
#include "foresight/predict/forecast_score.hpp"
#include "foresight/predict/predictor.hpp"
#include "foresight/track/tracked_pose.hpp"

namespace foresight {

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

std::string default_threshold_caveat(DetectionScore score, double threshold, bool threshold_given,
                                     double period_s, const std::string& fidelity_preset,
                                     const std::string& fidelity_name) {
  if (threshold_given || !fixed_threshold(score)) return "";
  if (fidelity_preset == "minimal" && std::abs(period_s - kDefaultThresholdPeriodS) < 1e-9)
    return "";
  char message[400];
  std::snprintf(message, sizeof message,
                "the default %s threshold %g was measured for the minimal fidelity at a 10 s "
                "period, not for %s at %g s; --score surprise sets its threshold from a "
                "false-alarm rate for any fidelity and period",
                to_string(score).c_str(), threshold, fidelity_name.c_str(), period_s);
  return message;
}

DecisionRegion decision_region(DetectionScore score, double threshold, double default_circle_m,
                               double default_ellipse) {
  DecisionRegion r;
  r.circle_threshold_m = score_in_metres(score) ? threshold : default_circle_m;
  r.ellipse_threshold = score == DetectionScore::mahalanobis ? threshold
                        : score == DetectionScore::surprise
                            ? std::sqrt(2.0 * std::log(10.0) * threshold)
                            : default_ellipse;
  return r;
}

void require_common_scoring(double threshold, double max_gap_s, double position_noise_m,
                            int threads) {
  require_non_negative("threshold", threshold, "");
  require_max_gap(max_gap_s);
  require_in_open_closed("position_noise_m", position_noise_m, 0.0, 1.0, "m");
  require_threads("threads", threads);
}

DetectorSettings detector_settings(const DetectorChoices& c, const SpreadCalibration& spread) {
  DetectorSettings s;
  static_cast<DetectorCoreSettings&>(s) = c;            // the settings chosen as they are
  require_whole_steps("period_s", s.period_s, 3600.0);  // before a rate is turned into a threshold
  if (c.false_alarm_rate_per_h && s.score != DetectionScore::surprise) {
    throw FieldError("false_alarm_rate_per_h",
                     "sets the threshold of the surprise score, not of " + to_string(s.score));
  }
  if (c.false_alarm_rate_per_h && c.threshold)
    throw FieldError("false_alarm_rate_per_h", "give it or the threshold, not both");
  s.threshold = c.threshold ? *c.threshold
                : c.false_alarm_rate_per_h
                    ? surprise_threshold(*c.false_alarm_rate_per_h, s.period_s)
                    : default_threshold(s.score, s.period_s);
  if (spread.present && spread.tracking_position_sd_m > 0.0) {
    s.position_noise_m = spread.tracking_position_sd_m;
    s.start_position_sd_m = spread.tracking_position_sd_m;
    s.start_heading_sd_rad = spread.tracking_heading_sd_rad;
  }
  if (c.position_noise_m) s.position_noise_m = *c.position_noise_m;
  validate(s);
  return s;
}

void validate(const DetectorSettings& s) {
  require_whole_steps("period_s", s.period_s, 3600.0);
  require_count("samples", s.samples, 3, 1000000);
  require_start_uncertainty(s.start_position_sd_m, s.start_heading_sd_rad);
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

WindowScorer::WindowScorer(int smooth_windows, DetectionScore score, double threshold)
    : smooth_windows_(std::size_t(smooth_windows)), score_(score), threshold_(threshold) {}

void WindowScorer::score(DetectionWindow& w) {
  recent_.emplace_back(w.skipped, w.distance_m);
  while (recent_.size() > smooth_windows_) recent_.pop_front();
  w.fault = false;
  if (w.skipped) return;
  double sum = 0.0;
  int n = 0;
  for (const auto& [skipped, distance] : recent_) {
    if (skipped) continue;
    sum += distance;
    ++n;
  }
  w.smoothed_m = sum / double(n);
  w.score = window_score(w, score_);
  w.fault = w.score >= threshold_;
  if (w.fault && !first_alarm_s_) first_alarm_s_ = w.t1_s;
}

void rescore(DetectionRun& run, int smooth_windows, DetectionScore score, double threshold) {
  run.settings.smooth_windows = smooth_windows;
  run.settings.score = score;
  run.settings.threshold = threshold;
  WindowScorer scorer(smooth_windows, score, threshold);
  for (DetectionWindow& w : run.windows) scorer.score(w);
  run.first_alarm_s = scorer.first_alarm_s();
}

DetectionRun detect(const Simulator& simulator, TrackStream& stream,
                    const DetectorSettings& settings, const DetectionObserver& observer) {
  LiveDetector live(simulator, settings, stream.source());
  DetectionRun run;
  run.source = stream.source();
  run.settings = settings;
  run.settings.cancel = nullptr;  // the caller's flag, not part of the result
  run.horizon_s = live.horizon_s();
  std::vector<DetectionWindow> closed;
  const auto keep = [&] {
    for (DetectionWindow& w : closed) {
      run.windows.push_back(std::move(w));
      if (observer.on_window) observer.on_window(run.windows.back(), stream.fraction_read());
    }
    closed.clear();
  };
  double t_s = 0.0;
  Pose2 pose;
  while (stream.next(t_s, pose)) {
    throw_if_cancelled(settings.cancel);
    if (observer.on_frame) observer.on_frame(t_s, pose);
    live.add_frame(t_s, pose, closed);
    keep();
  }
  live.finish(closed);
  keep();
  if (live.frames() < 2)
    throw InputError::in_file(stream.source(), "the run holds fewer than two frames");
  run.tracking_noise = live.tracking_noise();
  run.first_alarm_s = live.first_alarm_s();
  if (run.windows.empty()) {
    // Every frame has been read (the loop stops only at the end of the run).
    throw InputError::in_file(stream.source(),
                              "the run (tracked from " + number_text(*live.start_s()) + " to " +
                                  number_text(live.last_frame_s()) + " s) is shorter than one " +
                                  number_text(settings.period_s) + " s period");
  }
  const auto evaluated = std::find_if(run.windows.begin(), run.windows.end(),
                                      [](const DetectionWindow& w) { return !w.skipped; });
  if (evaluated == run.windows.end()) {
    throw InputError::in_file(
        stream.source(), "no window could be evaluated (all " + std::to_string(run.windows.size()) +
                             " skipped; the first: " + run.windows.front().skip_reason + ")");
  }
  return run;
}

DetectionRun detect(const Simulator& simulator, const RobotTrack& track,
                    const DetectorSettings& settings) {
  const std::unique_ptr<TrackStream> stream = stream_of(track);
  return detect(simulator, *stream, settings);
}

}  // namespace foresight
