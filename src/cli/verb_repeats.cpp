// `foresight repeats`: the repeated-runs analysis (the paper's Figs. 3-4): predicted against
// observed distributions from one nominal start, and TPR/FPR over time for a threshold.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/detect_shared.hpp"
#include "cli/verbs.hpp"
#include "detect/repeats.hpp"
#include "detect/roc.hpp"
#include "foresight/core/error.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "io/atomic_file.hpp"

namespace foresight::cli {
namespace {
namespace repeats_verb {

struct RepeatsOptions {
  CommonOptions common;
  DetectorFlags detector;
  std::vector<std::string> healthy;
  std::vector<std::string> faulty;
  std::string pose;
  double horizon_s = 20.0;
  double step_s = 0.5;
  std::string score = "distance";
  std::string start_sigma;
  std::string out_csv;
  std::string figures_dir;
};

nlohmann::json result_json(const RepeatsOptions& o, const Scene& scene, const RepeatsResult& r) {
  nlohmann::json j = settings_json(o.common, scene);
  j["fidelity"] = scene.fidelity.name;
  add_repeats_json(j, r);
  return j;
}

std::string rate_text(const std::optional<double>& v) {
  if (!v) return "   -";
  char b[16];
  std::snprintf(b, sizeof b, "%4.2f", *v);
  return b;
}

void print_text(const RepeatsResult& r, std::size_t healthy, std::size_t faulty) {
  const RepeatsSettings& s = r.settings;
  std::printf(
      "%zu healthy and %zu faulty runs against %d rollouts from (%.3f m, %.3f m, %.1f deg)\n",
      healthy, faulty, s.samples, s.nominal_start.x_m, s.nominal_start.y_m,
      s.nominal_start.theta_rad * 180.0 / M_PI);
  std::printf("a run is flagged when its %s is >= %.4g%s\n", to_string(s.score).c_str(),
              s.threshold, score_in_metres(s.score) ? " m" : "");
  std::printf("%7s %5s %5s %16s %24s\n", "t_s", "TPR", "FPR", "mean distance_m",
              "healthy in 50/90/99 %");
  for (std::size_t k = 0; k < r.tpr.size(); ++k) {
    double sum = 0.0;
    int n = 0;
    for (const RepeatsRun& run : r.runs)
      if (!std::isnan(run.distance_m[k])) sum += run.distance_m[k], ++n;
    const ForecastSummary& f = r.healthy_spread[k];
    std::printf("%7.2f %5s %5s %16.4f %14.2f/%.2f/%.2f\n", r.prediction.times_s[k],
                rate_text(r.tpr[k]).c_str(), rate_text(r.fpr[k]).c_str(), n ? sum / n : 0.0,
                f.coverage[0], f.coverage[1], f.coverage[2]);
  }
}

std::vector<RobotTrack> load_tracks(const std::vector<std::string>& files, const DetectorFlags& f,
                                    const TrackingCalibration& pivot) {
  std::vector<RobotTrack> tracks;
  tracks.reserve(files.size());
  for (const std::string& file : files) tracks.push_back(load_track(file, f, pivot));
  return tracks;
}

void run_repeats(const RepeatsOptions& o) {
  if (!o.out_csv.empty()) require_writable(o.out_csv);
  if (!o.figures_dir.empty()) require_figures_possible(o.figures_dir);
  RepeatsSettings s;
  s.nominal_start = parse_pose(o.pose, "--pose");
  s.horizon_s = o.horizon_s;
  s.step_s = o.step_s;
  s.samples = o.detector.choices.samples;
  s.score = parse_detection_score(o.score);
  s.threshold = o.detector.choices.threshold ? *o.detector.choices.threshold
                                             : default_repeats_threshold(s.score);
  s.max_gap_s = o.detector.choices.max_gap_s;
  s.seed = o.common.seed;
  s.threads = o.common.threads;
  const Scene scene = load_scene(o.common);
  warn_without_process_noise(scene);
  if (scene.calibration.spread.present && scene.calibration.spread.tracking_position_sd_m > 0.0)
    s.position_noise_m = scene.calibration.spread.tracking_position_sd_m;
  if (o.detector.choices.position_noise_m)
    s.position_noise_m = *o.detector.choices.position_noise_m;
  const StartSigma sigma = start_sigma(o.start_sigma, scene.calibration);
  s.start_position_sd_m = sigma.position_sd_m;
  s.start_heading_sd_rad = sigma.heading_sd_rad;
  validate(s);
  const auto simulator = make_simulator(scene);
  const auto healthy = load_tracks(o.healthy, o.detector, scene.calibration.tracking);
  const auto faulty = load_tracks(o.faulty, o.detector, scene.calibration.tracking);

  const auto t0 = std::chrono::steady_clock::now();
  const RepeatsResult r = analyse_repeats(*simulator, healthy, faulty, s);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::json j = result_json(o, scene, r);
  j["wall_time_s"] = wall_s;
  const std::vector<std::string> figures = write_outputs(
      "repeats", o.figures_dir, [&] { return repeats_figure_data(j, r, scene.arena.radius_m); },
      o.out_csv, [&] { return repeats_rates_csv(r); }, j);
  print_outcome(
      o.common.json, j, [&] { print_text(r, healthy.size(), faulty.size()); }, figures);
  if (!o.common.json) std::printf("%.2f s\n", wall_s);
}

void add_repeats_verb(CLI::App& app) {
  auto [cmd, o] = add_model_verb<RepeatsOptions>(
      app, "repeats", "repeated runs from one pose: predicted against observed, TPR/FPR over time",
      run_repeats);
  cmd->add_option("--healthy", o->healthy, "tracking files of the healthy runs")->required();
  cmd->add_option("--faulty", o->faulty, "tracking files of the faulty runs")->required();
  cmd->add_option("--pose", o->pose, "nominal start pose X,Y,DEG (m, m, deg)")->required();
  cmd->add_option("--horizon", o->horizon_s, "time analysed from the start (s)")
      ->capture_default_str();
  cmd->add_option("--step", o->step_s, "time grid step (s)")->capture_default_str();
  add_start_sigma_flag(*cmd, o->start_sigma);
  add_tracking_flags(*cmd, o->detector);
  cmd->add_option("--score", o->score, "score the threshold applies to")
      ->check(CLI::IsMember({"distance", "mahalanobis", "surprise"}))
      ->capture_default_str();
  cmd->add_option("--threshold", o->detector.choices.threshold,
                  "flag a run when its score is >= this (metres for distance; default " +
                      number_text(kDefaultRepeatsDistanceThresholdM) + " m, " +
                      number_text(kDefaultRepeatsMahalanobisThreshold) + " for mahalanobis, " +
                      number_text(kDefaultRepeatsSurpriseThreshold) +
                      " for surprise, -log10 of the p-value)");
  add_output_flags(*cmd, o->out_csv, "write t_s,tpr,fpr per time to FILE.csv", &o->figures_dir,
                   "the endpoint and rate figures");
}

const bool kRegistered = register_verb(50, add_repeats_verb);

}  // namespace repeats_verb
}  // namespace

}  // namespace foresight::cli
