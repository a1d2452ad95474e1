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
#include "foresight/predict/predictor.hpp"

namespace foresight {
namespace {

/// Slack on the last window's end, so that a run of exactly k periods has k windows although
/// its times are rounded to the microsecond.
constexpr double kEndToleranceS = 1e-6;

std::string text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// Predicts window `w` (its t0, t1 and index set) and fills its scores, or marks it skipped.
void predict_window(const Simulator& simulator, const RobotTrack& track,
                    const DetectorSettings& settings, DetectionWindow& w) {
  const PoseAtTime start = pose_at(track, w.t0_s, settings.max_gap_s);
  const PoseAtTime end = pose_at(track, w.t1_s, settings.max_gap_s);
  if (!start.available || !end.available) {
    w.skipped = true;
    w.skip_reason = !start.available ? "no pose at t0 = " + text(w.t0_s) + " s: " + start.reason
                                     : "no pose at t1 = " + text(w.t1_s) + " s: " + end.reason;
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
  const PredictionRequest request{w.start, settings.period_s, settings.samples, w.seed,
                                  settings.threads};
  Prediction p = predict(simulator, request);
  w.predicted_mean_m = p.mean_m;
  w.predicted_cov_m2 = p.cov_m2;
  w.endpoints = std::move(p.endpoints);
  const std::array<double, 2> o{w.observed.x_m, w.observed.y_m};
  w.distance_m = std::hypot(o[0] - p.mean_m[0], o[1] - p.mean_m[1]);
  w.mahalanobis = mahalanobis_distance(o, p.mean_m, p.cov_m2, settings.position_noise_m);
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
  }
  return "distance";
}

DetectionScore parse_detection_score(const std::string& t) {
  for (DetectionScore s :
       {DetectionScore::distance, DetectionScore::smoothed, DetectionScore::mahalanobis})
    if (t == to_string(s)) return s;
  throw FieldError("score", "must be distance, smoothed or mahalanobis, got '" + t + "'");
}

bool score_in_metres(DetectionScore score) { return score != DetectionScore::mahalanobis; }

double default_threshold(DetectionScore score) {
  switch (score) {
    case DetectionScore::distance:
      return kDefaultDistanceThresholdM;
    case DetectionScore::smoothed:
      return kDefaultSmoothedThresholdM;
    case DetectionScore::mahalanobis:
      return kDefaultMahalanobisThreshold;
  }
  return kDefaultDistanceThresholdM;
}

void require_common_scoring(double threshold, double max_gap_s, double position_noise_m,
                            int threads) {
  require_non_negative("threshold", threshold, "");
  require_non_negative("max_gap_s", max_gap_s, " of seconds");
  require_in_open_closed("position_noise_m", position_noise_m, 0.0, 1.0, "m");
  require_threads("threads", threads);
}

void validate(const DetectorSettings& s) {
  require_whole_steps("period_s", s.period_s, 3600.0);
  require_count("samples", s.samples, 1, 1000000);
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
  if (run.windows.empty()) {
    // Every frame has been read (the loop stops only at the end of the run).
    throw InputError::in_file(
        stream.source(), "the run (tracked from " + text(start) + " to " + text(buffer.t_s.back()) +
                             " s) is shorter than one " + text(settings.period_s) + " s period");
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
