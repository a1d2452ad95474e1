#pragma once
/// \file The repeated-runs analysis (the paper's Figs. 3-4): the distribution predicted from one
/// nominal start pose against the observed poses of repeated healthy and faulty runs from
/// (about) that pose, and the rates at which a threshold flags them over time.
///
/// At each time t of the grid, run r is flagged when its score at t is >= the threshold:
///   distance     |o_r(t) - mu(t)|                                     (metres)
///   mahalanobis  sqrt((o_r - mu)^T (S(t) + sigma^2 I)^-1 (o_r - mu))  (dimensionless)
/// with mu(t), S(t) the predicted mean and covariance at t. TPR(t) is the fraction of faulty
/// runs flagged, FPR(t) the fraction of healthy runs flagged, among the runs tracked at t.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "foresight/detect/detector.hpp"
#include "foresight/predict/forecast_score.hpp"
#include "foresight/rollout/simulator.hpp"
#include "foresight/track/tracked_pose.hpp"
#include "predict/prediction_over_time.hpp"

namespace foresight {

/// The default thresholds of the repeated-runs analysis, by the rule of suggested_threshold()
/// (roc.hpp) applied to the 15 recorded healthy repeats (../shared/data/recorded/repeats) over
/// 0-20 s every 0.5 s, from (0.2 m, -0.2 m, 45 deg), minimal model, the calibration with the
/// fitted motion model, N = 100, seed 1: largest healthy distance 15.5 mm, largest
/// Mahalanobis 10.7. `foresight repeats` prints them again (healthy_max, suggested_threshold).
inline constexpr double kDefaultRepeatsDistanceThresholdM = 0.020;
inline constexpr double kDefaultRepeatsMahalanobisThreshold = 15.0;
/// For the surprise: a run flagged where its p-value is at most 1 %.
inline constexpr double kDefaultRepeatsSurpriseThreshold = 2.0;
/// The default threshold of the analysis for `score` (distance, mahalanobis or surprise).
double default_repeats_threshold(DetectionScore score);

/// What the analysis is told. Plain values with defaults; validate() checks them.
struct RepeatsSettings {
  Pose2 nominal_start;  ///< where every run was meant to start
  double horizon_s = 20.0;
  double step_s = 0.5;  ///< time grid; a whole number of 10 ms steps dividing the horizon
  int samples = 100;
  DetectionScore score = DetectionScore::distance;  ///< distance or mahalanobis
  double threshold = kDefaultRepeatsDistanceThresholdM;
  double max_gap_s = DetectorSettings{}.max_gap_s;
  double position_noise_m = DetectorSettings{}.position_noise_m;  ///< the tracking's noise
  /// How far a run's hand-placed start may be from the nominal one (the calibration's
  /// placed-start spread): each rollout draws its start from it.
  double start_position_sd_m = 0.0;
  double start_heading_sd_rad = 0.0;
  std::uint64_t seed = 1;
  int threads = 0;
};

/// Throws FieldError (naming the field) unless the horizon is in (0, 3600] s, samples in
/// [3, 1000000], the score distance, mahalanobis or surprise, the start uncertainties in
/// [0, 0.1] m and [0, pi] rad, the threshold finite and >= 0, max_gap_s
/// >= 0, position_noise_m in (0, 1] and threads in [0, 1024]. The step is checked by
/// predict_over_time.
void validate(const RepeatsSettings& settings);

/// One observed run on the time grid.
struct RepeatsRun {
  std::string source;
  bool faulty = false;
  std::optional<Pose2> start;                  ///< tracked pose at t = 0, if any
  std::vector<std::optional<Pose2>> observed;  ///< pose at times_s[k]; unset: not tracked then
  std::vector<double> distance_m;              ///< |o - mu| at times_s[k]; NaN when unobserved
  std::vector<double> mahalanobis;             ///< NaN when unobserved
  std::vector<double> p_value;                 ///< forecast_score.hpp; NaN when unobserved
  std::vector<double> surprise;                ///< -log10(p_value); NaN when unobserved
};

/// The analysis.
struct RepeatsResult {
  RepeatsSettings settings;
  PredictionOverTime prediction;  ///< from the nominal start, on the time grid
  std::vector<RepeatsRun> runs;   ///< healthy runs first, then faulty, in the given order
  /// Per time: rates among the runs observed then; unset when no run of that kind was.
  std::vector<std::optional<double>> tpr, fpr;
  std::vector<int> healthy_observed, faulty_observed;
  /// The largest score of any healthy run at any time (0 when none was observed): what the
  /// rule of suggested_threshold() (roc.hpp) chooses a threshold from.
  double healthy_max_distance_m = 0.0;
  double healthy_max_mahalanobis = 0.0;
  /// Per time: how the prediction explains the healthy runs observed then (coverage of the
  /// 50/90/99 % regions, mean log and energy scores; forecast_score.hpp).
  std::vector<ForecastSummary> healthy_spread;
};

/// Runs the analysis. Times are on each run's own clock (t = 0 its start). Throws InputError
/// for bad settings, no healthy or no faulty run, or a nominal start the simulator refuses.
RepeatsResult analyse_repeats(const Simulator& simulator, const std::vector<RobotTrack>& healthy,
                              const std::vector<RobotTrack>& faulty,
                              const RepeatsSettings& settings);

/// The rates over time as CSV, what `foresight repeats --out` writes: t_s,tpr,fpr,
/// healthy_observed,faulty_observed, one row per time (a rate with no run observed left empty).
std::string repeats_rates_csv(const RepeatsResult& r);

}  // namespace foresight
