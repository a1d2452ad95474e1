// The repeated-runs analysis (see detect/repeats.hpp).
#include "detect/repeats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "core/checks.hpp"
#include "core/rng.hpp"
#include "foresight/core/error.hpp"
#include "foresight/predict/predictor.hpp"

namespace foresight {
namespace {

RepeatsRun observe(const RobotTrack& track, bool faulty, const PredictionOverTime& p,
                   const RepeatsSettings& s, std::size_t index,
                   std::vector<std::vector<ForecastScore>>& healthy_scores) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  RepeatsRun run;
  run.source = track.source;
  run.faulty = faulty;
  const std::size_t n = p.times_s.size();
  run.observed.resize(n);
  run.distance_m.assign(n, kNaN);
  run.mahalanobis.assign(n, kNaN);
  run.p_value.assign(n, kNaN);
  run.surprise.assign(n, kNaN);
  for (std::size_t k = 0; k < n; ++k) {
    const PoseAtTime at = pose_at(track, p.times_s[k], s.max_gap_s);
    if (!at.available) continue;
    run.observed[k] = at.pose;
    const std::array<double, 2> o{at.pose.x_m, at.pose.y_m};
    // Each run and time its own observation noise.
    const ForecastScore f =
        score_forecast(p.poses[k], o, s.position_noise_m, Rng(s.seed, index * n + k).next());
    run.distance_m[k] = f.error_m;
    run.mahalanobis[k] = f.mahalanobis;
    run.p_value[k] = f.p_value;
    run.surprise[k] = -std::log10(std::max(f.p_value, 1e-300));
    if (!faulty) healthy_scores[k].push_back(f);
  }
  run.start = run.observed.front();  // times_s[0] = 0
  return run;
}

}  // namespace

double default_repeats_threshold(DetectionScore score) {
  return score == DetectionScore::mahalanobis ? kDefaultRepeatsMahalanobisThreshold
         : score == DetectionScore::surprise  ? kDefaultRepeatsSurpriseThreshold
                                              : kDefaultRepeatsDistanceThresholdM;
}

void validate(const RepeatsSettings& s) {
  require_in_open_closed("horizon_s", s.horizon_s, 0.0, 3600.0, "s");
  require_count("samples", s.samples, 3, 1000000);
  if (s.score == DetectionScore::smoothed)
    throw FieldError("score",
                     "must be distance, mahalanobis or surprise (the repeated-runs analysis)");
  require_start_uncertainty(s.start_position_sd_m, s.start_heading_sd_rad);
  require_common_scoring(s.threshold, s.max_gap_s, s.position_noise_m, s.threads);
}

RepeatsResult analyse_repeats(const Simulator& simulator, const std::vector<RobotTrack>& healthy,
                              const std::vector<RobotTrack>& faulty, const RepeatsSettings& s) {
  validate(s);
  if (healthy.empty()) throw FieldError("healthy", "must hold at least one run");
  if (faulty.empty()) throw FieldError("faulty", "must hold at least one run");
  RepeatsResult r;
  r.settings = s;
  PredictionRequest request{s.nominal_start, s.horizon_s, s.samples, s.seed, s.threads};
  request.start_position_sd_m = s.start_position_sd_m;
  request.start_heading_sd_rad = s.start_heading_sd_rad;
  // The runs are tracked from when they already drive (the recorded repeats move at 2 cm/s in
  // their first frame): the rollouts start moving too.
  request.start_moving = true;
  r.prediction = predict_over_time(simulator, request, s.step_s);
  std::vector<std::vector<ForecastScore>> healthy_scores(r.prediction.times_s.size());
  for (const RobotTrack& t : healthy)
    r.runs.push_back(observe(t, false, r.prediction, s, r.runs.size(), healthy_scores));
  for (const RobotTrack& t : faulty)
    r.runs.push_back(observe(t, true, r.prediction, s, r.runs.size(), healthy_scores));
  for (const auto& scores : healthy_scores) r.healthy_spread.push_back(summarise_forecasts(scores));

  const std::size_t n = r.prediction.times_s.size();
  r.tpr.resize(n);
  r.fpr.resize(n);
  r.healthy_observed.assign(n, 0);
  r.faulty_observed.assign(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    int flagged[2] = {0, 0}, observed[2] = {0, 0};
    for (const RepeatsRun& run : r.runs) {
      const double score = s.score == DetectionScore::mahalanobis ? run.mahalanobis[k]
                           : s.score == DetectionScore::surprise  ? run.surprise[k]
                                                                  : run.distance_m[k];
      if (std::isnan(score)) continue;
      observed[run.faulty] += 1;
      flagged[run.faulty] += score >= s.threshold ? 1 : 0;
    }
    r.healthy_observed[k] = observed[0];
    r.faulty_observed[k] = observed[1];
    if (observed[0] > 0) r.fpr[k] = double(flagged[0]) / observed[0];
    if (observed[1] > 0) r.tpr[k] = double(flagged[1]) / observed[1];
  }
  for (const RepeatsRun& run : r.runs) {
    if (run.faulty) continue;
    for (const double v : run.distance_m)
      if (!std::isnan(v)) r.healthy_max_distance_m = std::max(r.healthy_max_distance_m, v);
    for (const double v : run.mahalanobis)
      if (!std::isnan(v)) r.healthy_max_mahalanobis = std::max(r.healthy_max_mahalanobis, v);
  }
  return r;
}

std::string repeats_rates_csv(const RepeatsResult& r) {
  std::ostringstream s;
  s.precision(17);
  s << "t_s,tpr,fpr,healthy_observed,faulty_observed\n";
  for (std::size_t k = 0; k < r.tpr.size(); ++k) {
    s << r.prediction.times_s[k] << ",";
    if (r.tpr[k]) s << *r.tpr[k];
    s << ",";
    if (r.fpr[k]) s << *r.fpr[k];
    s << "," << r.healthy_observed[k] << "," << r.faulty_observed[k] << "\n";
  }
  return s.str();
}

}  // namespace foresight
