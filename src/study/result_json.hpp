#pragma once
// The JSON records of the library's results, as `foresight` writes them (../shared/spec/cli.md)
// and a sweep or another front end can: forecast summaries, faults, the scoring of a detection,
// a detection run and its figure paths, the curves of a ROC period, a repeats analysis and its
// figure data, a live body's summary. One description per record; the front ends add their
// own settings (files, flags) beside it.
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "detect/live_monitor.hpp"
#include "detect/repeats.hpp"
#include "detect/roc.hpp"
#include "foresight/control/fault.hpp"
#include "foresight/core/pose.hpp"
#include "foresight/detect/detector.hpp"
#include "foresight/predict/forecast_score.hpp"
#include "foresight/predict/predictor.hpp"
#include "foresight/rollout/simulator.hpp"

namespace foresight {

/// A value that may be missing, as JSON: the number or null.
nlohmann::json optional_json(const std::optional<double>& v);

/// [x, y, theta] of a pose (metres, metres, radians).
nlohmann::json pose_json(const Pose2& p);

/// A predicted pose distribution's summary: mean_m [x, y], cov_m2 [[..], [..]] and
/// mean_theta_rad (its endpoints are not in it).
nlohmann::json pose_distribution_json(const PoseDistribution& d);

/// One field of a forecast summary's record: its JSON key and its value.
struct ForecastSummaryField {
  const char* key;
  nlohmann::json (*value)(const ForecastSummary&);
};

/// The fields of a forecast summary's record, described once: windows, coverage_50/90/99,
/// mean_log_score, mean_energy_score_m, mean_error_m, median_mahalanobis, max_mahalanobis,
/// p_value_cramer_von_mises (ForecastSummary's members, in its units).
extern const std::array<ForecastSummaryField, 10> kForecastSummaryFields;

/// A forecast summary's record: every field of kForecastSummaryFields.
nlohmann::json forecast_summary_json(const ForecastSummary& summary);

/// The fields of kForecastSummaryFields named in `keys` (each must be one of theirs: another is a
/// programming error, std::out_of_range).
nlohmann::json forecast_summary_json(const ForecastSummary& summary,
                                     const std::vector<std::string>& keys);

/// The faults as a run's settings record them (`fault`): their text, each fault's kind, target,
/// value, onset and robot (when it names one), and the wheels' scales once every fault has begun
/// (left_scale, right_scale; in a swarm the first robot's).
nlohmann::json faults_json(const Faults& faults);

/// Sets the keys every detection result records about its score: score_name, threshold,
/// threshold_unit ("m" or "1"), max_gap_s and position_noise_m.
void add_scoring_json(nlohmann::json& j, DetectionScore score, double threshold, double max_gap_s,
                      double position_noise_m);

/// The JSON of one window (the fields of ../shared/spec/cli.md plus index, seed, skipped and
/// skip_reason); scores are null for a skipped window. With `endpoints`, also the predicted
/// endpoints as `endpoints_m` [[x, y]...].
nlohmann::json window_json(const DetectionWindow& w, bool endpoints);

/// Sets what a detection run records into `j`: its settings (period_s, samples, smooth_windows,
/// the scoring keys), horizon_s, the windows (with `endpoints`, their predicted endpoints),
/// windows_skipped, first_alarm_s, and with a known `onset_s` the latency and the false alarms
/// before it (run_alarms; null without an onset).
void add_detection_run_json(nlohmann::json& j, const DetectionRun& run, bool endpoints,
                            const std::optional<double>& onset_s);

/// Sets what a swarm's detection run records into `j`: its settings as add_detection_run_json
/// sets them, `neighbours`, and `bodies` [{`body`, and what add_detection_run_json sets of that
/// robot's run but its settings: `windows`, `windows_skipped`, `first_alarm_s`, and with a known
/// `onset_s` `latency_s` and `false_alarms_before_onset`}], in the order of the run's bodies.
void add_swarm_run_json(nlohmann::json& j, const SwarmDetectionRun& run, bool endpoints,
                        const std::optional<double>& onset_s);

/// Sampling step of the trajectories drawn in the detection figures (s).
inline constexpr double kFigureStepS = 0.1;

/// The observed trajectory of a detection run, sampled every kFigureStepS as its frames stream
/// past: [[t_s, x_m, y_m]...].
class ObservedPath {
 public:
  /// Takes the frame at `t_s` when kFigureStepS has passed since the last one taken.
  void add(double t_s, const Pose2& p);
  /// The path taken so far (left empty).
  nlohmann::json take() { return std::move(path_); }

 private:
  nlohmann::json path_ = nlohmann::json::array();
  double next_t_s_ = 0.0;
};

/// Per scored window of `data["windows"]` (the windows of `run`), the predicted mean path and a
/// few rollout paths, predicted again with `simulator` and sampled every kFigureStepS: what the
/// trajectory figure draws besides the observed path (predicted_path_m, rollout_paths_m).
void add_predicted_paths(nlohmann::json& data, const Simulator& simulator, const DetectionRun& run);

/// What every figure needs besides its data: the arena radius, and the decision region's
/// circle (a distance, metres) and ellipse (a Mahalanobis distance) thresholds.
nlohmann::json figure_context(double arena_radius_m, const DecisionRegion& region);

/// The ROC of one period: its AUC and raw curve, the operating point's alarms, and per score
/// its curve, zero-FPR threshold and alarms there; with `with_windows`, every run's windows.
nlohmann::json period_roc_json(const PeriodRoc& r, bool with_windows);

/// Sets what a repeats analysis records into `j`: its settings, times, healthy spread, TPR and
/// FPR over time, the predicted moments, the healthy maxima and suggested thresholds, and per
/// run its scores over time.
void add_repeats_json(nlohmann::json& j, const RepeatsResult& r);

/// What the repeats figures draw besides the result `j`: the observed positions on the grid,
/// the predicted positions at the panel times (a quarter, half and all of the horizon), and
/// the figure context for the arena of radius `arena_radius_m`.
nlohmann::json repeats_figure_data(nlohmann::json j, const RepeatsResult& r, double arena_radius_m);

/// One body's summary of a live run, with its latency (run_alarms' rule) when known.
nlohmann::json live_body_json(const LiveBodySummary& b, const std::optional<double>& latency_s);

}  // namespace foresight
