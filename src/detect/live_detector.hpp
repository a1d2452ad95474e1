#pragma once
/// \file The detector of detector.hpp fed one tracked frame at a time, as frames arrive: each
/// window's prediction starts (on a thread of its own) as soon as the frame after its start is
/// in, so that its verdict is ready when the frame after its end arrives. detect() is a loop
/// over it, so a live run gives the windows, scores and flags of detect() on the whole file, bit
/// for bit, for the same settings.
#include <cstddef>
#include <future>
#include <optional>
#include <string>
#include <vector>

#include "foresight/core/pose.hpp"
#include "foresight/detect/detector.hpp"
#include "foresight/predict/predictor.hpp"
#include "foresight/rollout/simulator.hpp"
#include "foresight/track/tracked_pose.hpp"
#include "foresight/track/tracking_noise.hpp"

namespace foresight {

/// The windows' loop of a live detector (LiveDetector, LiveSwarmDetector): `start()` starts the
/// current window's prediction when it can, `close()` closes the window when it can and says
/// whether it did; both again while a window closes.
template <class Start, class Close>
void advance_windows(const Start& start, const Close& close) {
  do {
    start();
  } while (close());
}

/// Slack on a window's ends, so that a run of exactly k periods has k windows although its
/// times are rounded to the microsecond (pose_at counts times within 1 us of a frame as the
/// frame, so a frame beyond t + kEndToleranceS means every frame pose_at(t) may use is in).
inline constexpr double kEndToleranceS = 1e-6;

/// A live detector's frame buffer is pruned when it holds more frames than this.
inline constexpr std::size_t kPruneAbove = 64;

/// Removes the frames of `buffer` that no pose_at(buffer, t, ...) with t >= `from_s` needs: all
/// but the last frame that lies before from_s (beyond the time tolerance).
void drop_frames_before(RobotTrack& buffer, double from_s);

/// Fills the scores of window `w` (its start, observed pose and seed set) from its predicted
/// distribution `p`, as detect() scores every window (forecast_score.hpp; the p-value's
/// observation noise drawn from w.seed).
void score_prediction(PoseDistribution p, double position_noise_m, DetectionWindow& w);

/// LiveDetector::refusal's reason for a frame at `t_s` that lies `windows` periods after the
/// start `start_s`, in a run of `frames` frames before it (the last at `last_s`): the windows up to
/// it outnumber LiveDetector::max_windows(frames + 1). Nothing when they do not.
std::optional<std::string> frame_refusal(double t_s, double windows, std::size_t frames,
                                         double start_s, double last_s);

class LiveDetector {
 public:
  /// `simulator` must outlive the detector. Throws FieldError for bad settings (validate()).
  LiveDetector(const Simulator& simulator, const DetectorSettings& settings, std::string source);
  /// Waits for a prediction still running.
  ~LiveDetector();
  LiveDetector(const LiveDetector&) = delete;
  LiveDetector& operator=(const LiveDetector&) = delete;

  /// Windows a run may have without the frames that bound them: kWindowAllowance +
  /// kWindowsPerFrame a frame. A run's windows are bounded by its frames, not by its clock's
  /// extremes: one frame far beyond the rest (or a start far before them) would otherwise make
  /// every window up to it, each skipped, without bound in time and memory.
  static constexpr std::size_t kWindowAllowance = 10000;
  static constexpr std::size_t kWindowsPerFrame = 2;
  /// kWindowAllowance + kWindowsPerFrame * frames.
  static std::size_t max_windows(std::size_t frames);
  /// Why a frame at `t_s` (after the last one) would be refused: the windows up to it would
  /// outnumber max_windows of the frames with it (the message, without the source); nothing
  /// when it is taken. The first frame is never refused here (see add_frame).
  std::optional<std::string> refusal(double t_s) const;

  /// Adds the next tracked frame (its time after the previous frame's; robot centre pose).
  /// The windows it closes are appended to `closed`, in order, with every score, the smoothed
  /// distance, the chosen score and the fault flag set as rescore() sets them. Throws
  /// InputError (the source, the refusal()) for a frame refusal() refuses, and FieldError
  /// (start_s) when the settings' start lies more than max_windows(1) periods before the first
  /// frame; either leaves the detector as it was.
  void add_frame(double t_s, const Pose2& pose, std::vector<DetectionWindow>& closed);
  /// The input has ended: closes the windows its last frames allow, as detect() does, and
  /// forgets the one that runs past the end.
  void finish(std::vector<DetectionWindow>& closed);

  /// Frames added so far.
  std::size_t frames() const { return frames_; }
  /// Time of the last frame added (meaningful once frames() > 0).
  double last_frame_s() const { return buffer_.t_s.empty() ? 0.0 : buffer_.t_s.back(); }
  /// Start of the first window (set by the first frame, or by the settings' start_s).
  std::optional<double> start_s() const { return start_s_; }
  /// t1 of the first window that raised the fault flag.
  std::optional<double> first_alarm_s() const { return scorer_.first_alarm_s(); }
  /// Windows closed so far, and of them skipped and flagged.
  int windows() const { return next_index_; }
  int skipped_windows() const { return skipped_; }
  int fault_windows() const { return faults_; }
  /// The tracking noise of the frames so far (tracking_noise.hpp).
  TrackingNoise tracking_noise() const { return noise_.estimate(); }
  /// The horizon predicted (the period in whole control steps).
  double horizon_s() const { return horizon_s_; }
  const DetectorSettings& settings() const { return settings_; }

 private:
  /// Starts the current window's prediction once its start pose is known: when a frame after t0
  /// is in, or at the end.
  void try_start(bool ended);
  /// Closes the current window when a frame after t1 is in (or at the end, when t1 is not past
  /// the last frame); returns whether it did.
  bool try_close(bool ended, std::vector<DetectionWindow>& closed);
  double t0_of(int index) const;
  /// The windows from the start to `t_s` (0 before it): (t_s - start) / period.
  double windows_up_to(double t_s) const;

  const Simulator& simulator_;
  DetectorSettings settings_;
  std::string source_;
  double horizon_s_ = 0.0;
  RobotTrack buffer_;  ///< the frames from just before the next time needed on
  TrackingNoiseEstimator noise_;
  std::size_t frames_ = 0;
  std::optional<double> start_s_;
  int next_index_ = 0;  ///< the current window
  bool started_ = false;
  PoseAtTime start_pose_;               ///< the current window's, once started
  std::string refused_start_;           ///< the simulator's refusal of that start, if any
  std::uint64_t seed_ = 0;              ///< the current window's (window_seed)
  std::future<Prediction> prediction_;  ///< the current window's, while running
  WindowScorer scorer_;
  int skipped_ = 0;
  int faults_ = 0;
};

}  // namespace foresight
