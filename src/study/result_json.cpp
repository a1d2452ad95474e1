#include "study/result_json.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "control/fault_runtime.hpp"
#include "foresight/detect/alarms.hpp"
#include "predict/prediction_over_time.hpp"
#include "study/window_json.hpp"

namespace foresight {

nlohmann::json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json pose_json(const Pose2& p) { return {p.x_m, p.y_m, p.theta_rad}; }

nlohmann::json pose_distribution_json(const PoseDistribution& d) {
  return {{"mean_m", d.mean_m}, {"cov_m2", d.cov_m2}, {"mean_theta_rad", d.mean_theta_rad}};
}

const std::array<ForecastSummaryField, 10> kForecastSummaryFields{{
    {"windows", [](const ForecastSummary& s) { return nlohmann::json(s.count); }},
    {"coverage_50", [](const ForecastSummary& s) { return nlohmann::json(s.coverage[0]); }},
    {"coverage_90", [](const ForecastSummary& s) { return nlohmann::json(s.coverage[1]); }},
    {"coverage_99", [](const ForecastSummary& s) { return nlohmann::json(s.coverage[2]); }},
    {"mean_log_score", [](const ForecastSummary& s) { return nlohmann::json(s.mean_log_score); }},
    {"mean_energy_score_m",
     [](const ForecastSummary& s) { return nlohmann::json(s.mean_energy_score_m); }},
    {"mean_error_m", [](const ForecastSummary& s) { return nlohmann::json(s.mean_error_m); }},
    {"median_mahalanobis",
     [](const ForecastSummary& s) { return nlohmann::json(s.median_mahalanobis); }},
    {"max_mahalanobis", [](const ForecastSummary& s) { return nlohmann::json(s.max_mahalanobis); }},
    {"p_value_cramer_von_mises",
     [](const ForecastSummary& s) { return nlohmann::json(s.p_value_cramer_von_mises); }},
}};

nlohmann::json forecast_summary_json(const ForecastSummary& s) {
  nlohmann::json j = nlohmann::json::object();
  for (const ForecastSummaryField& f : kForecastSummaryFields) j[f.key] = f.value(s);
  return j;
}

nlohmann::json forecast_summary_json(const ForecastSummary& s,
                                     const std::vector<std::string>& keys) {
  nlohmann::json j = nlohmann::json::object();
  for (const std::string& key : keys) {
    const auto f = std::find_if(kForecastSummaryFields.begin(), kForecastSummaryFields.end(),
                                [&](const ForecastSummaryField& g) { return key == g.key; });
    if (f == kForecastSummaryFields.end())
      throw std::out_of_range("not a forecast summary field: " + key);
    j[key] = f->value(s);
  }
  return j;
}

nlohmann::json faults_json(const Faults& faults) {
  nlohmann::json list = nlohmann::json::array();
  for (const Fault& f : faults.list) {
    nlohmann::json item = {{"text", format_fault(f)},
                           {"kind", fault_kind_name(f.kind)},
                           {"target", fault_target_name(f)},
                           {"onset_s", f.onset_s}};
    if (f.robot != kEveryRobot) item["robot"] = swarm_robot_name(f.robot);
    if (f.kind == FaultKind::wheel_scale) item["scale"] = f.value;
    if (f.kind == FaultKind::wheel_bias) item["bias_steps_s"] = f.value;
    if (f.kind == FaultKind::ir_noisy) item["noise_sd"] = f.value;
    list.push_back(item);
  }
  // The wheels' scales once every fault has begun (1 and 1 for a robot without a scale fault),
  // of the first robot of a swarm (the faults that name none or it).
  const FaultSchedule schedule(faults.of_robot(0));
  const FaultEffect& last =
      schedule.healthy() ? schedule.none() : schedule.effect(schedule.onsets_s().size() - 1);
  return {{"text", format_faults(faults)},
          {"faults", list},
          {"left_scale", last.wheel_scale[kLeftWheel]},
          {"right_scale", last.wheel_scale[kRightWheel]}};
}

void add_scoring_json(nlohmann::json& j, DetectionScore score, double threshold, double max_gap_s,
                      double position_noise_m) {
  j["score_name"] = to_string(score);
  j["threshold"] = threshold;
  j["threshold_unit"] = score_in_metres(score) ? "m" : "1";
  j["max_gap_s"] = max_gap_s;
  j["position_noise_m"] = position_noise_m;
}

nlohmann::json window_json(const DetectionWindow& w, bool endpoints) {
  nlohmann::json j = window_record_json(w);
  if (endpoints && !w.skipped) {
    nlohmann::json e = nlohmann::json::array();
    for (const Pose2& p : w.endpoints) e.push_back({p.x_m, p.y_m});
    j["endpoints_m"] = std::move(e);
  }
  return j;
}

namespace {
/// The settings a detection run records: period_s, horizon_s, samples, smooth_windows and the
/// scoring keys.
void add_run_settings_json(nlohmann::json& j, const DetectorSettings& s, double horizon_s) {
  j["period_s"] = s.period_s;
  j["horizon_s"] = horizon_s;
  j["samples"] = s.samples;
  j["smooth_windows"] = s.smooth_windows;
  add_scoring_json(j, s.score, s.threshold, s.max_gap_s, s.position_noise_m);
}
}  // namespace

void add_detection_run_json(nlohmann::json& j, const DetectionRun& run, bool endpoints,
                            const std::optional<double>& onset_s) {
  add_run_settings_json(j, run.settings, run.horizon_s);
  j["windows"] = nlohmann::json::array();
  int skipped = 0;
  for (const DetectionWindow& w : run.windows) {
    j["windows"].push_back(window_json(w, endpoints));
    skipped += w.skipped ? 1 : 0;
  }
  j["windows_skipped"] = skipped;
  j["first_alarm_s"] = run.first_alarm_s ? nlohmann::json(*run.first_alarm_s) : nullptr;
  j["onset_s"] = onset_s ? nlohmann::json(*onset_s) : nullptr;
  j["latency_s"] = nullptr;
  j["false_alarms_before_onset"] = nullptr;
  if (onset_s) {
    const RunAlarms alarms = run_alarms(run, onset_s);
    if (alarms.latency_s) j["latency_s"] = *alarms.latency_s;
    j["false_alarms_before_onset"] = alarms.false_alarm_windows;
  }
}

void add_swarm_run_json(nlohmann::json& j, const SwarmDetectionRun& run, bool endpoints,
                        const std::optional<double>& onset_s) {
  add_run_settings_json(j, run.settings, run.horizon_s);
  j["onset_s"] = optional_json(onset_s);
  j["neighbours"] = to_string(run.neighbours);
  j["bodies"] = nlohmann::json::array();
  for (std::size_t k = 0; k < run.robots.size(); ++k) {
    nlohmann::json b;
    add_detection_run_json(b, run.robots[k], endpoints, onset_s);
    nlohmann::json body{{"body", run.bodies[k]}};  // the settings are the run's, given once
    for (const char* key :
         {"windows", "windows_skipped", "first_alarm_s", "latency_s", "false_alarms_before_onset"})
      body[key] = std::move(b[key]);
    j["bodies"].push_back(std::move(body));
  }
}

void ObservedPath::add(double t_s, const Pose2& p) {
  if (!path_.empty() && t_s + 1e-9 < next_t_s_) return;
  path_.push_back({t_s, p.x_m, p.y_m});
  next_t_s_ = t_s + kFigureStepS;
}

namespace {
/// Predicted rollout paths drawn per window, besides the mean path.
constexpr int kFigurePathsPerWindow = 5;
}  // namespace

void add_predicted_paths(nlohmann::json& data, const Simulator& simulator,
                         const DetectionRun& run) {
  for (std::size_t k = 0; k < run.windows.size(); ++k) {
    const DetectionWindow& w = run.windows[k];
    if (w.skipped) continue;
    const PredictionRequest request{w.start, run.horizon_s, run.settings.samples, w.seed,
                                    run.settings.threads};
    const PredictionOverTime p = predict_over_time(simulator, request, kFigureStepS);
    nlohmann::json mean = nlohmann::json::array(), paths = nlohmann::json::array();
    const std::size_t shown = std::min<std::size_t>(kFigurePathsPerWindow, p.poses[0].size());
    for (std::size_t i = 0; i < shown; ++i) paths.push_back(nlohmann::json::array());
    for (std::size_t t = 0; t < p.times_s.size(); ++t) {
      mean.push_back(p.mean_m[t]);
      for (std::size_t i = 0; i < shown; ++i)
        paths[i].push_back({p.poses[t][i].x_m, p.poses[t][i].y_m});
    }
    data["windows"][k]["predicted_path_m"] = std::move(mean);
    data["windows"][k]["rollout_paths_m"] = std::move(paths);
  }
}

nlohmann::json figure_context(double arena_radius_m, const DecisionRegion& region) {
  return {{"arena_radius_m", arena_radius_m},
          {"circle_threshold_m", region.circle_threshold_m},
          {"ellipse_threshold", region.ellipse_threshold}};
}

namespace {

/// A threshold for JSON: +infinity (the first ROC point) as null, which JSON cannot hold.
nlohmann::json threshold_json(double t) {
  return std::isfinite(t) ? nlohmann::json(t) : nlohmann::json(nullptr);
}

nlohmann::json points_json(const RocCurve& c, const char* threshold_key) {
  nlohmann::json points = nlohmann::json::array();
  for (const RocPoint& p : c.points) {
    points.push_back(
        {{threshold_key, threshold_json(p.threshold)}, {"tpr", p.tpr}, {"fpr", p.fpr}});
  }
  return points;
}

nlohmann::json alarms_json(const AlarmSummary& a) {
  nlohmann::json latencies = nlohmann::json::array();
  for (const auto& l : a.latency_s) latencies.push_back(optional_json(l));
  return {{"threshold", threshold_json(a.threshold)},
          {"true_positives", a.true_positives},
          {"positives", a.positives},
          {"false_positives", a.false_positives},
          {"negatives", a.negatives},
          {"tpr", a.positives ? double(a.true_positives) / a.positives : 0.0},
          {"fpr", a.negatives ? double(a.false_positives) / a.negatives : 0.0},
          {"false_alarms_per_hour", a.false_alarms_per_hour},
          {"false_alarm_episodes", a.false_alarm_episodes},
          {"healthy_hours", a.healthy_hours},
          {"latency_s", latencies},
          {"faulty_runs", a.faulty_runs},
          {"detected_runs", a.detected_runs},
          {"mean_latency_s", optional_json(a.mean_latency_s)},
          {"max_latency_s", optional_json(a.max_latency_s)}};
}

nlohmann::json runs_windows_json(const std::vector<LabelledRun>& runs) {
  nlohmann::json list = nlohmann::json::array();
  for (const LabelledRun& lr : runs) {
    nlohmann::json run{{"tracking", lr.run.source},
                       {"onset_s", optional_json(lr.onset_s)},
                       {"windows", nlohmann::json::array()}};
    for (const DetectionWindow& w : lr.run.windows) run["windows"].push_back(window_json(w, false));
    list.push_back(std::move(run));
  }
  return list;
}

}  // namespace

nlohmann::json period_roc_json(const PeriodRoc& r, bool with_windows) {
  const RocCurve& raw = r.curves[0];
  nlohmann::json j{{"period_s", r.period_s},
                   {"auc", raw.auc},
                   {"points", points_json(raw, "threshold_m")},
                   {"positives", raw.positives},
                   {"negatives", raw.negatives},
                   {"operating", alarms_json(r.operating)},
                   {"scores", nlohmann::json::object()}};
  for (const DetectionScore score : kDetectionScores) {
    const int k = static_cast<int>(score);
    const RocCurve& c = r.curves[k];
    j["scores"][to_string(score)] = {
        {"auc", c.auc},
        {"tpr_at_zero_fpr", c.tpr_at_zero_fpr},
        {"zero_fpr_threshold", threshold_json(c.zero_fpr_threshold)},
        {"healthy_max", c.healthy_max},
        {"suggested_threshold", suggested_threshold(c.healthy_max, score_in_metres(score))},
        {"unit", score_in_metres(score) ? "m" : "1"},
        {"points", points_json(c, "threshold")},
        {"at_zero_fpr", alarms_json(r.at_zero_fpr[k])}};
  }
  if (with_windows) j["runs"] = runs_windows_json(r.runs);
  return j;
}

namespace {

/// Times drawn as endpoint panels in the repeats figure: a quarter, half and all of the horizon.
constexpr double kFigureFractions[] = {0.25, 0.5, 1.0};

nlohmann::json numbers_json(const std::vector<double>& v) {
  nlohmann::json j = nlohmann::json::array();
  for (const double x : v) j.push_back(std::isnan(x) ? nlohmann::json(nullptr) : nlohmann::json(x));
  return j;
}

nlohmann::json repeats_runs_json(const std::vector<RepeatsRun>& runs) {
  nlohmann::json list = nlohmann::json::array();
  for (const RepeatsRun& run : runs) {
    list.push_back({{"tracking", run.source},
                    {"faulty", run.faulty},
                    {"start", run.start ? pose_json(*run.start) : nlohmann::json(nullptr)},
                    {"distance_m", numbers_json(run.distance_m)},
                    {"mahalanobis", numbers_json(run.mahalanobis)},
                    {"p_value", numbers_json(run.p_value)},
                    {"surprise", numbers_json(run.surprise)}});
  }
  return list;
}

}  // namespace

void add_repeats_json(nlohmann::json& j, const RepeatsResult& r) {
  const RepeatsSettings& s = r.settings;
  j["nominal_start"] = pose_json(s.nominal_start);
  j["horizon_s"] = s.horizon_s;
  j["step_s"] = s.step_s;
  j["samples"] = s.samples;
  j["start_sigma"] = {{"position_m", s.start_position_sd_m},
                      {"heading_rad", s.start_heading_sd_rad}};
  add_scoring_json(j, s.score, s.threshold, s.max_gap_s, s.position_noise_m);
  j["times_s"] = r.prediction.times_s;
  j["healthy_spread"] = nlohmann::json::array();
  for (const ForecastSummary& f : r.healthy_spread)
    j["healthy_spread"].push_back(forecast_summary_json(f));
  j["tpr"] = nlohmann::json::array();
  j["fpr"] = nlohmann::json::array();
  for (std::size_t k = 0; k < r.tpr.size(); ++k) {
    j["tpr"].push_back(optional_json(r.tpr[k]));
    j["fpr"].push_back(optional_json(r.fpr[k]));
  }
  j["healthy_observed"] = r.healthy_observed;
  j["faulty_observed"] = r.faulty_observed;
  j["predicted_mean_m"] = r.prediction.mean_m;
  j["predicted_cov_m2"] = r.prediction.cov_m2;
  j["healthy_max"] = {{"distance_m", r.healthy_max_distance_m},
                      {"mahalanobis", r.healthy_max_mahalanobis}};
  j["suggested_threshold"] = {
      {"distance_m", suggested_threshold(r.healthy_max_distance_m, true)},
      {"mahalanobis", suggested_threshold(r.healthy_max_mahalanobis, false)}};
  j["runs"] = repeats_runs_json(r.runs);
}

nlohmann::json repeats_figure_data(nlohmann::json j, const RepeatsResult& r,
                                   double arena_radius_m) {
  const std::size_t last = r.prediction.times_s.size() - 1;
  nlohmann::json shown = nlohmann::json::array();
  nlohmann::json positions = nlohmann::json::array();
  for (std::size_t k = 0; k <= last; ++k) {
    nlohmann::json at = nlohmann::json::array();
    bool wanted = false;
    for (const double f : kFigureFractions)
      wanted = wanted || k == static_cast<std::size_t>(std::llround(f * double(last)));
    if (wanted) {
      shown.push_back(k);
      for (const Pose2& p : r.prediction.poses[k]) at.push_back({p.x_m, p.y_m});
    }
    positions.push_back(std::move(at));
  }
  j["figure_times_index"] = std::move(shown);
  j["predicted_positions_m"] = std::move(positions);
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    nlohmann::json observed = nlohmann::json::array();
    for (const auto& p : r.runs[i].observed)
      observed.push_back(p ? nlohmann::json{p->x_m, p->y_m} : nlohmann::json(nullptr));
    j["runs"][i]["observed_m"] = std::move(observed);
  }
  j["figure"] =
      figure_context(arena_radius_m, decision_region(r.settings.score, r.settings.threshold,
                                                     kDefaultRepeatsDistanceThresholdM,
                                                     kDefaultRepeatsMahalanobisThreshold));
  return j;
}

nlohmann::json live_body_json(const LiveBodySummary& b, const std::optional<double>& latency_s) {
  return {{"body", b.name},
          {"frames", b.frames},
          {"windows", b.windows},
          {"windows_skipped", b.skipped_windows},
          {"fault_windows", b.fault_windows},
          {"first_alarm_s", optional_json(b.first_alarm_s)},
          {"fault", b.first_alarm_s.has_value()},
          {"lost", b.lost},
          {"last_frame_s", b.frames > 0 ? nlohmann::json(b.last_frame_s) : nullptr},
          {"tracking_noise",
           {{"position_sd_m", b.tracking_noise.position_sd_m},
            {"heading_sd_rad", b.tracking_noise.heading_sd_rad}}},
          {"latency_s", optional_json(latency_s)}};
}

}  // namespace foresight
