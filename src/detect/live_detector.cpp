// The detector fed frame by frame (see detect/live_detector.hpp).
#include "detect/live_detector.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "foresight/control/controller.hpp"
#include "foresight/core/error.hpp"
#include "foresight/predict/forecast_score.hpp"

namespace foresight {
namespace {

/// p-values are kept above this (a surprise of at most 300 decades), so that the surprise of
/// an observation far beyond every rollout is finite.
constexpr double kSmallestPValue = 1e-300;
/// XORed into a window's seed for the observation noise its p-value draws.
constexpr std::uint64_t kObservationSeedMask = 0x6F62736572766564ULL;  // "observed"

}  // namespace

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

void score_prediction(PoseDistribution p, double position_noise_m, DetectionWindow& w) {
  w.predicted_mean_m = p.mean_m;
  w.predicted_cov_m2 = p.cov_m2;
  const std::array<double, 2> o{w.observed.x_m, w.observed.y_m};
  // The observation noise drawn for the p-value from the window's seed, apart from its rollouts.
  const ForecastScore f =
      score_forecast(p.endpoints, o, position_noise_m, w.seed ^ kObservationSeedMask);
  w.predicted_median_m = median_position(p.endpoints);
  w.distance_m = std::hypot(o[0] - w.predicted_median_m[0], o[1] - w.predicted_median_m[1]);
  w.endpoints = std::move(p.endpoints);
  w.mahalanobis = f.mahalanobis;
  w.p_value = f.p_value;
  w.surprise = -std::log10(std::max(f.p_value, kSmallestPValue));
  w.log_score = f.log_score;
  w.energy_score_m = f.energy_score_m;
}

LiveDetector::LiveDetector(const Simulator& simulator, const DetectorSettings& settings,
                           std::string source)
    : simulator_(simulator),
      settings_(settings),
      source_(std::move(source)),
      scorer_(settings.smooth_windows, settings.score, settings.threshold) {
  validate(settings_);
  horizon_s_ = double(std::llround(settings_.period_s / kControlPeriodS)) * kControlPeriodS;
  buffer_.source = source_;
  start_s_ = settings_.start_s;
}

LiveDetector::~LiveDetector() {
  if (prediction_.valid()) prediction_.wait();
}

double LiveDetector::t0_of(int index) const {
  // Times as start + i P (not by accumulation), so that window i is the same in every run.
  return *start_s_ + double(index) * settings_.period_s;
}

std::size_t LiveDetector::max_windows(std::size_t frames) {
  return kWindowAllowance + kWindowsPerFrame * frames;
}

double LiveDetector::windows_up_to(double t_s) const {
  const double start = start_s_ ? *start_s_ : t_s;
  return std::max(0.0, (t_s - start) / settings_.period_s);
}

std::optional<std::string> frame_refusal(double t_s, double windows, std::size_t frames,
                                         double start_s, double last_s) {
  const std::size_t most = LiveDetector::max_windows(frames + 1);
  if (windows <= double(most)) return std::nullopt;
  return "frame at t = " + number_text(t_s) + " s is " + number_text(std::floor(windows)) +
         " windows after the start (t = " + number_text(start_s) + " s): a run of " +
         std::to_string(frames + 1) + " frames has at most " + std::to_string(most) +
         " (its last frame before it at t = " + number_text(last_s) + " s)";
}

std::optional<std::string> LiveDetector::refusal(double t_s) const {
  if (frames_ == 0) return std::nullopt;
  return frame_refusal(t_s, windows_up_to(t_s), frames_, *start_s_, buffer_.t_s.back());
}

void LiveDetector::add_frame(double t_s, const Pose2& pose, std::vector<DetectionWindow>& closed) {
  if (!buffer_.t_s.empty() && !(t_s > buffer_.t_s.back())) {
    throw InputError::in_file(
        source_, "frame at t = " + number_text(t_s) + " s is not after the previous one");
  }
  if (frames_ == 0 && windows_up_to(t_s) > double(max_windows(1))) {
    throw FieldError("start_s", "is " + number_text(std::floor(windows_up_to(t_s))) +
                                    " windows before the first frame (t = " + number_text(t_s) +
                                    " s), more than the " + std::to_string(max_windows(1)) +
                                    " a run may start with");
  }
  if (const std::optional<std::string> why = refusal(t_s)) throw InputError::in_file(source_, *why);
  buffer_.t_s.push_back(t_s);
  buffer_.pose.push_back(pose);
  noise_.add(t_s, pose);
  ++frames_;
  if (!start_s_) start_s_ = t_s;
  // Windows start once the run has two frames (a run of one frame has none).
  if (frames_ < 2) return;
  advance_windows([&] { try_start(false); }, [&] { return try_close(false, closed); });
  if (buffer_.size() > kPruneAbove) {
    // What is still needed: the frames around the current window's start, or once it has
    // started, around its end.
    const double t0 = t0_of(next_index_);
    drop_frames_before(buffer_, started_ ? t0 + settings_.period_s : t0);
  }
}

void LiveDetector::finish(std::vector<DetectionWindow>& closed) {
  if (frames_ < 2) return;
  advance_windows([&] { try_start(true); }, [&] { return try_close(true, closed); });
  if (prediction_.valid()) prediction_.wait();
}

void LiveDetector::try_start(bool ended) {
  if (started_) return;
  const double t0 = t0_of(next_index_);
  if (!ended && !(buffer_.t_s.back() > t0 + kEndToleranceS)) return;
  if (ended && t0 + settings_.period_s > buffer_.t_s.back() + kEndToleranceS) return;
  started_ = true;
  seed_ = window_seed(settings_.seed, next_index_);
  refused_start_.clear();
  start_pose_ = pose_at(buffer_, t0, settings_.max_gap_s);
  if (!start_pose_.available) return;
  try {
    simulator_.check_start(start_pose_.pose);
  } catch (const InputError& e) {
    refused_start_ = std::string("the model refuses the start pose: ") + e.what();
    return;
  }
  PredictionRequest request{start_pose_.pose, settings_.period_s, settings_.samples, seed_,
                            settings_.threads};
  request.start_position_sd_m = settings_.start_position_sd_m;
  request.start_heading_sd_rad = settings_.start_heading_sd_rad;
  request.start_moving = true;  // tracked during a run: already driving
  request.cancel = settings_.cancel;
  const Simulator& simulator = simulator_;
  prediction_ =
      std::async(std::launch::async, [&simulator, request] { return predict(simulator, request); });
}

bool LiveDetector::try_close(bool ended, std::vector<DetectionWindow>& closed) {
  if (!started_) return false;
  DetectionWindow w;
  w.index = next_index_;
  w.t0_s = t0_of(next_index_);
  w.t1_s = w.t0_s + settings_.period_s;
  const double last = buffer_.t_s.back();
  // Closed by a frame after t1 (every frame around t1 is in), or at the end when t1 is not
  // past the last frame; a window that runs past the end is not closed.
  if (ended ? w.t1_s > last + kEndToleranceS : !(last > w.t1_s + kEndToleranceS)) return false;
  w.seed = seed_;
  const PoseAtTime end = pose_at(buffer_, w.t1_s, settings_.max_gap_s);
  std::optional<Prediction> prediction;
  if (prediction_.valid()) prediction = prediction_.get();
  if (!start_pose_.available) {
    w.skipped = true;
    w.skip_reason = "no pose at t0 = " + number_text(w.t0_s) + " s: " + start_pose_.reason;
  } else if (!end.available) {
    w.skipped = true;
    w.skip_reason = "no pose at t1 = " + number_text(w.t1_s) + " s: " + end.reason;
  } else if (!refused_start_.empty()) {
    w.skipped = true;
    w.skip_reason = refused_start_;
  }
  if (start_pose_.available && end.available) w.start = start_pose_.pose;
  if (!w.skipped) {
    w.observed = end.pose;
    score_prediction(std::move(*prediction), settings_.position_noise_m, w);
    if (!settings_.keep_endpoints) w.endpoints = std::vector<Pose2>();
  }
  scorer_.score(w);
  skipped_ += w.skipped ? 1 : 0;
  faults_ += w.fault ? 1 : 0;
  closed.push_back(std::move(w));
  ++next_index_;
  started_ = false;
  return true;
}

}  // namespace foresight
