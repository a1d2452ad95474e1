#pragma once
/// \file The run-time fault detector: every period P, re-initialise the model from the tracked
/// pose at t0, predict N rollouts for P seconds, and compare the observed pose at t0 + P with
/// the predicted distribution.
///
/// Scores of window i (observed position o, predicted mean mu, predicted covariance S, the
/// rollouts' median position m (per coordinate), the tracking's position noise sigma;
/// forecast_score.hpp):
///   distance_m    d_i = |o - m|       (the paper's classifier, whose narrow predictions had
///                       m = mu; with per-rollout gains a few far rollouts drag mu off the
///                       nominal path, at walls between the ways the robot may turn, where m
///                       stays: on the recorded runs its healthy windows err 10-25 % less)
///   smoothed_m    s_i = mean of d_j over the scored windows j in [i - K + 1, i]
///                       (the paper's moving average over K windows; skipped windows are left
///                       out of the average, so the first windows average fewer than K)
///   mahalanobis   m_i = sqrt((o - mu)^T (S + sigma^2 I)^-1 (o - mu))   (the decision ellipse)
///   surprise      u_i = -log10(p_i), p_i the window's p-value: the predicted probability of an
///                       observation at least as far out as o (uniform on healthy windows when
///                       the spread is right)
/// The window raises the fault flag when the chosen score is >= the threshold. For the surprise,
/// a false-alarm rate R per hour of run gives the threshold: with P-second windows a healthy
/// window must be flagged with probability alpha = R P / 3600, i.e. when p_i <= alpha:
///   threshold = -log10(R P / 3600).
/// The rollouts start from the tracked pose with the tracking's uncertainty (position and
/// heading standard deviations), each drawing its own start.
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "foresight/core/pose.hpp"
#include "foresight/export.hpp"
#include "foresight/rollout/simulator.hpp"
#include "foresight/track/track_stream.hpp"
#include "foresight/track/tracked_pose.hpp"
#include "foresight/track/tracking_noise.hpp"

namespace foresight {

/// The score a threshold applies to.
enum class DetectionScore {
  distance,     ///< d_i, metres
  smoothed,     ///< s_i, metres
  mahalanobis,  ///< m_i, dimensionless
  surprise,     ///< u_i = -log10(p_i), decades
};

/// Every score, in the order of the enum.
inline constexpr int kDetectionScoreCount = 4;
inline constexpr DetectionScore kDetectionScores[kDetectionScoreCount] = {
    DetectionScore::distance, DetectionScore::smoothed, DetectionScore::mahalanobis,
    DetectionScore::surprise};

/// "distance", "smoothed", "mahalanobis", "surprise".
FORESIGHT_API std::string to_string(DetectionScore score);
/// Parses the names of to_string; throws FieldError (score) otherwise.
FORESIGHT_API DetectionScore parse_detection_score(const std::string& text);
/// Whether a score is a length in metres (distance, smoothed) rather than dimensionless.
FORESIGHT_API bool score_in_metres(DetectionScore score);

/// The default thresholds, by the rule of suggested_threshold() (roc.hpp: 1.2 times the largest
/// healthy score, rounded up to 5 mm or 5) applied to the 36 healthy windows of the recorded
/// long runs (../shared/data/recorded/long: healthy_a, healthy_b, and fault_at_60s_a/b before
/// 60 s) with the minimal model and the calibration of calibration/epuck.yaml that has the
/// fitted motion model (wheel noise 16.2 steps/s, lag, wheel geometry, pivot), P = 10 s, K = 3,
/// N = 100, seed 1, before the calibration held a spread section (the per-step noise alone, the
/// paper's model). Largest healthy scores measured: distance 58.2 mm, smoothed 30.7 mm,
/// Mahalanobis 30.8. With the calibrated spread the Mahalanobis distances of healthy windows
/// are far smaller, so its fixed default is lax; the surprise's default is set by a rate.
/// `foresight roc --runs MANIFEST --period 10` prints them again (healthy_max, suggested_threshold)
/// for another calibration, fidelity or period; the defaults belong to P = 10 s.
inline constexpr double kDefaultDistanceThresholdM = 0.070;
inline constexpr double kDefaultSmoothedThresholdM = 0.040;
inline constexpr double kDefaultMahalanobisThreshold = 40.0;
/// The false-alarm rate the detector is set for when no threshold is given (per hour of run).
inline constexpr double kDefaultFalseAlarmRatePerH = 1.0;

/// The surprise threshold that flags healthy P-second windows at `rate_per_h` false alarms an
/// hour: -log10(rate_per_h P / 3600). Throws FieldError unless the rate is positive and finite
/// and at most one alarm a window.
FORESIGHT_API double surprise_threshold(double rate_per_h, double period_s);

/// The default threshold for `score` at period `period_s`: the fixed ones above, and for the
/// surprise the threshold of kDefaultFalseAlarmRatePerH.
FORESIGHT_API double default_threshold(DetectionScore score, double period_s);

/// Whether `score`'s default threshold depends on the fidelity and the period it was measured
/// for (the fixed ones: distance, smoothed, mahalanobis), which default_threshold gives for
/// `minimal` at 10 s.
FORESIGHT_API bool fixed_threshold(DetectionScore score);

/// The period the fixed default thresholds were measured at (with the minimal fidelity).
inline constexpr double kDefaultThresholdPeriodS = 10.0;

/// Why the threshold `threshold` of `score` at `period_s` may not hold for the fidelity
/// `fidelity_name` (whose preset is `fidelity_preset`): a fixed default (the threshold not given,
/// `threshold_given` false) applied other than to the minimal fidelity at kDefaultThresholdPeriodS.
/// Empty when it holds; else a sentence for a warning.
FORESIGHT_API std::string default_threshold_caveat(DetectionScore score, double threshold,
                                                   bool threshold_given, double period_s,
                                                   const std::string& fidelity_preset,
                                                   const std::string& fidelity_name);

/// What a figure draws of the decision: a circle about the predicted median (a distance,
/// metres) and an ellipse about the predicted mean (a Mahalanobis distance).
struct DecisionRegion {
  double circle_threshold_m = 0.0;
  double ellipse_threshold = 0.0;
};

/// The decision region of `threshold` on `score`: the threshold itself on its own kind (a
/// distance in metres, or the Mahalanobis distance), for the surprise the ellipse a Gaussian
/// prediction's p-value threshold p = 10^-threshold gives (squared Mahalanobis distance
/// 2 ln(1 / p)), and `default_circle_m` or `default_ellipse` for the kind not applied.
FORESIGHT_API DecisionRegion decision_region(DetectionScore score, double threshold,
                                             double default_circle_m, double default_ellipse);

/// The detector's settings a user chooses as they are (a command's flags, a Python call's
/// arguments), with their defaults: the part DetectorSettings and DetectorChoices share, declared
/// once.
struct DetectorCoreSettings {
  double period_s = 10.0;  ///< P: window length and re-initialisation period
  int samples = 100;       ///< N: rollouts per window
  int smooth_windows = 3;  ///< K: windows in the moving average (1: no smoothing)
  DetectionScore score = DetectionScore::surprise;
  double max_gap_s = 0.2;  ///< longest tracking gap bridged by interpolation
  std::uint64_t seed = 1;
  int threads = 0;  ///< 0: all cores; results do not depend on it
};

/// Everything the detector is told. Plain values with defaults; validate() checks them.
struct DetectorSettings : DetectorCoreSettings {
  /// On `score`, in its unit; the default is that of kDefaultFalseAlarmRatePerH at 10 s.
  double threshold = -std::log10(kDefaultFalseAlarmRatePerH * 10.0 / 3600.0);
  /// sigma, the tracking's position noise (> 0): what it adds to an observed position (the
  /// calibration's spread section holds the one measured on the recorded runs, 0.25 mm).
  double position_noise_m = 0.25e-3;
  /// The uncertainty of a tracked start (the tracking's noise: position and heading).
  double start_position_sd_m = 0.25e-3;
  double start_heading_sd_rad = 2.6e-3;
  /// Start of the first window; unset: the first tracked frame of the run.
  std::optional<double> start_s;
  /// Keep each window's N predicted endpoints (DetectionWindow::endpoints); off, a long run's
  /// result stays small whatever N.
  bool keep_endpoints = true;
  /// When set, polled between frames and by each window's prediction (PredictionRequest::
  /// cancel): once it is true, detect() throws Cancelled. Not a setting of the result.
  const std::atomic<bool>* cancel = nullptr;
};

/// Throws FieldError unless threshold is finite and >= 0, max_gap_s finite and >= 0,
/// position_noise_m in (0, 1] and threads in [0, 1024]: the checks the detector's and the
/// repeated-runs analysis' settings share.
FORESIGHT_API void require_common_scoring(double threshold, double max_gap_s,
                                          double position_noise_m, int threads);

/// Throws FieldError (naming the field) unless period_s is in (0, 3600] and a whole number of at
/// least one 10 ms control step, samples in [3, 1000000], smooth_windows in [1, 1000], the
/// threshold finite and >= 0, max_gap_s >= 0, position_noise_m in (0, 1], the start
/// uncertainties in [0, 0.1] m and [0, pi] rad, start_s finite, and threads in [0, 1024].
FORESIGHT_API void validate(const DetectorSettings& settings);

/// What a user chooses of the detector (a command's flags, a Python call's arguments); the
/// threshold and the tracking's noise follow from these and the calibration (detector_settings).
struct DetectorChoices : DetectorCoreSettings {
  std::optional<double> threshold;  ///< unset: the false-alarm rate's, else default_threshold
  std::optional<double> false_alarm_rate_per_h;  ///< for the surprise only
  std::optional<double> position_noise_m;        ///< unset: the calibration's tracking noise
};

/// The settings of `choices`: the threshold given, or for the surprise that of the false-alarm
/// rate given (surprise_threshold), or default_threshold(score, period_s); the observation noise
/// and the start's uncertainty the tracking noise `spread` holds (when it holds one: present,
/// position sd > 0) unless position_noise_m is given. Throws FieldError for a period that is
/// not whole control steps, a rate with another score or with a threshold, a rate out of range,
/// and whatever validate() refuses.
FORESIGHT_API DetectorSettings detector_settings(const DetectorChoices& choices,
                                                 const SpreadCalibration& spread);

/// One window [t0, t1 = t0 + P] of a run.
struct DetectionWindow {
  int index = 0;  ///< i: t0 = start + i P
  double t0_s = 0.0;
  double t1_s = 0.0;
  bool skipped = false;     ///< no tracked pose at t0 or t1, or a start the model refuses
  std::string skip_reason;  ///< when skipped: why
  std::uint64_t seed = 0;   ///< the seed of this window's prediction (window_seed)
  Pose2 start;              ///< tracked robot pose at t0 (the re-initialisation)
  Pose2 observed;           ///< tracked robot pose at t1
  std::array<double, 2> predicted_mean_m{};
  std::array<std::array<double, 2>, 2> predicted_cov_m2{};
  std::array<double, 2> predicted_median_m{};  ///< m, the centre distance_m is measured from
  std::vector<Pose2> endpoints;                ///< the N predicted poses at t1
  double distance_m = 0.0;
  double smoothed_m = 0.0;
  double mahalanobis = 0.0;
  double p_value = 1.0;         ///< p_i
  double surprise = 0.0;        ///< -log10(p_i)
  double log_score = 0.0;       ///< log density of o under the prediction (nats)
  double energy_score_m = 0.0;  ///< energy score of the prediction at o (metres)
  double score = 0.0;           ///< the chosen score
  bool fault = false;           ///< score >= threshold
};

/// A detection run over one tracked run.
struct DetectionRun {
  std::string source;  ///< the tracking file
  DetectorSettings settings;
  double horizon_s = 0.0;                ///< the horizon actually predicted (whole control steps)
  std::vector<DetectionWindow> windows;  ///< every window, skipped ones included, by index
  /// t1 of the first window that raised the fault flag; unset when none did.
  std::optional<double> first_alarm_s;
  /// The run's own tracking noise, estimated from all its frames (tracking_noise.hpp), to hold
  /// against the settings' position_noise_m and start uncertainty.
  TrackingNoise tracking_noise;
};

/// The seed of window `index`'s prediction: the first output of random stream `index` of
/// `seed`, so every window has its own streams and no result depends on the thread count.
FORESIGHT_API std::uint64_t window_seed(std::uint64_t seed, int index);

/// sqrt(d^T (cov + sigma^2 I)^-1 d) for the offset d = observed - mean (metres).
FORESIGHT_API double mahalanobis_distance(const std::array<double, 2>& observed_m,
                                          const std::array<double, 2>& mean_m,
                                          const std::array<std::array<double, 2>, 2>& cov_m2,
                                          double position_noise_m);

/// What a caller may watch while the detector reads a run (both optional).
struct DetectionObserver {
  /// Every tracked frame, as it is read.
  std::function<void(double t_s, const Pose2& pose)> on_frame;
  /// Every window, once predicted and scored (its smoothed distance and fault flag set), with
  /// the fraction of the input read so far.
  std::function<void(const DetectionWindow& window, double fraction_read)> on_window;
};

/// Runs the detector over a run read frame by frame: windows i = 0, 1, ... with
/// t0 = start + i P while t1 <= the last tracked frame. A window is skipped (with the reason)
/// when the pose at t0 or t1 is unavailable (pose_at with settings.max_gap_s) or when the
/// simulator refuses the start. A loop over a LiveDetector (live_detector.hpp), each window's
/// prediction running while its frames are read. Only a few frames are held, so memory does
/// not grow with the length of the run (beyond one small record per window, and the endpoints
/// when settings.keep_endpoints). Throws InputError for bad settings, a run shorter than one
/// period, a run none of whose windows could be evaluated (every one skipped), or a bad frame
/// anywhere in the stream.
DetectionRun detect(const Simulator& simulator, TrackStream& stream,
                    const DetectorSettings& settings, const DetectionObserver& observer = {});

/// The same over a track in memory.
FORESIGHT_API DetectionRun detect(const Simulator& simulator, const RobotTrack& track,
                                  const DetectorSettings& settings);

/// How a swarm's detector (detect_swarm) predicts the robots other than the one a window scores.
enum class NeighbourModel {
  /// The others move along their tracked paths through the window (ReplayedRobot: poses[k] the
  /// tracked pose at t0 + k control steps, interpolated as pose_at does): one prediction per
  /// robot, which needs the window's end before it can start. A faulty neighbour cannot make a
  /// healthy robot look faulty.
  replayed,
  /// The others are simulated too, each from its tracked pose at t0: one prediction of the whole
  /// swarm per window gives every robot's distribution at once (usable where only the start is
  /// known).
  simulated,
};

/// The neighbour model `detect --swarm` uses unless told otherwise.
inline constexpr NeighbourModel kDefaultNeighbourModel = NeighbourModel::replayed;

/// "replayed", "simulated".
FORESIGHT_API std::string to_string(NeighbourModel model);
/// Parses the names of to_string; throws FieldError (neighbours) otherwise.
FORESIGHT_API NeighbourModel parse_neighbour_model(const std::string& text);

/// The seed of robot `robot`'s window `index` in a swarm (0-based robot in the order of the
/// bodies): the first output of random stream index + robot * kRobotStreamStride of `seed`, so
/// each robot's windows draw their own streams, and robot 0's is window_seed(seed, index) (a
/// swarm of one gives the windows of detect()). With NeighbourModel::replayed it is the seed of
/// robot `robot`'s own prediction; with NeighbourModel::simulated the window's one swarm
/// prediction has robot 0's seed (robot j drawing its streams s + j * kRobotStreamStride of it,
/// SwarmStart), and robot `robot`'s seed draws only the observation noise of its p-value. It is
/// DetectionWindow::seed of that robot's window.
FORESIGHT_API std::uint64_t swarm_window_seed(std::uint64_t seed, int index, int robot);

/// A detection run over a tracked swarm: the windows of each robot, scored per robot as
/// detect() scores one (forecast_score, p-value, threshold, smoothing, first alarm).
struct SwarmDetectionRun {
  std::string source;  ///< the tracking file
  DetectorSettings settings;
  NeighbourModel neighbours = kDefaultNeighbourModel;
  double horizon_s = 0.0;           ///< the horizon actually predicted (whole control steps)
  std::vector<std::string> bodies;  ///< the robots' names, in order
  /// One run a body, in the order of `bodies` (source: the tracking file; windows i of every
  /// robot share t0 and t1).
  std::vector<DetectionRun> robots;
};

/// Runs the detector over a swarm's tracks (`tracks[j]` robot j, named `bodies[j]`; robot
/// centre poses on one clock): windows i = 0, 1, ... with t0 = start + i P (start: settings'
/// start_s, else the first frame of any robot) while t1 <= the last frame of any robot. In
/// window i every robot starts from its tracked pose at t0 (pose_at with settings.max_gap_s),
/// and robot j's prediction accounts for the others as `neighbours` says. A robot without a
/// pose at t0 or t1 (lost by the tracker) has its window skipped ("lost: no pose at ..."),
/// and the others' predictions take it as a replayed robot held at its last known pose before
/// t1 (replayed) or t0 (simulated), when it has one. A window whose swarm start the simulator
/// refuses (Simulator::check_swarm_start: robots overlapping, outside the arena) is skipped for
/// the robots it concerns with the simulator's reason. The windows are those the streaming form
/// (detect/swarm_detector.hpp) gives on the same frames, bit for bit, and with one robot those
/// of detect(). Throws InputError for bad settings, no robot, two robots of one name, tracks
/// and bodies of different counts, a run shorter than one period, or every window of every
/// robot skipped.
FORESIGHT_API SwarmDetectionRun detect_swarm(const Simulator& simulator,
                                             const std::vector<RobotTrack>& tracks,
                                             const std::vector<std::string>& bodies,
                                             const DetectorSettings& settings,
                                             NeighbourModel neighbours);

/// The replayed path of a tracked robot through a window: poses[k] = pose_at(track, t0_s + k *
/// kControlPeriodS, max_gap_s) for k = 0 .. control_steps (the window's start to its end), each
/// pose that is unavailable replaced by the one before it (held); poses[0], when the pose at t0
/// is unavailable, is the last tracked frame before t0 (its last known pose). Empty when there is
/// none (nothing is known of the robot at t0).
FORESIGHT_API ReplayedRobot replayed_path(const RobotTrack& track, double t0_s,
                                          std::int64_t control_steps, double max_gap_s);

/// The value of `score` for a scored window.
FORESIGHT_API double window_score(const DetectionWindow& window, DetectionScore score);

/// Sets the smoothed distance, the chosen score and the fault flag of a run's windows given one
/// by one in index order, each as it closes: the mean distance over the scored windows among the
/// last `smooth_windows` (oldest first), the score, and score >= threshold (a skipped window is
/// never flagged). rescore() is a loop over it, and a LiveDetector scores each window with it.
class FORESIGHT_API WindowScorer {
 public:
  WindowScorer(int smooth_windows, DetectionScore score, double threshold);
  void score(DetectionWindow& w);
  /// t1 of the first window flagged so far.
  std::optional<double> first_alarm_s() const { return first_alarm_s_; }

 private:
  std::size_t smooth_windows_;
  DetectionScore score_;
  double threshold_;
  std::deque<std::pair<bool, double>> recent_;  ///< (skipped, distance_m), oldest first
  std::optional<double> first_alarm_s_;
};

/// Recomputes the smoothed score of every window for `smooth_windows` windows, then the chosen
/// score, the fault flags and the first alarm for (`score`, `threshold`); settings records them.
/// Lets ROC analyses try many thresholds without predicting again.
FORESIGHT_API void rescore(DetectionRun& run, int smooth_windows, DetectionScore score,
                           double threshold);

}  // namespace foresight
