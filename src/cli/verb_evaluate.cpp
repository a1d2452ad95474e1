// `foresight evaluate ir|motion`: how well a calibration explains recorded data it may not have
// been fitted to.
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "calibrate/motion_evaluation.hpp"
#include "cli/verbs.hpp"
#include "detect/run_manifest.hpp"
#include "foresight/calibrate/ir_evaluation.hpp"
#include "foresight/calibrate/ir_sweep.hpp"
#include "foresight/calibrate/spread_fit.hpp"
#include "foresight/core/error.hpp"
#include "foresight/model/calibration.hpp"
#include "foresight/model/fidelity.hpp"
#include "foresight/predict/predictor.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "foresight/track/floor_track.hpp"
#include "foresight/track/tracked_pose.hpp"
#include "io/shipped_files.hpp"
#include "study/fit_json.hpp"

namespace foresight::cli {
namespace {
namespace evaluate_verb {

struct EvaluateIrOptions {
  std::string sweep;
  std::string calibration_yaml;
  std::string model = "auto";  ///< auto (ray when the calibration has it), ray, lookup
  int rays = 0;
  bool json = false;
};

void run_ir(const EvaluateIrOptions& o) {
  const Calibration c = load_calibration(or_shipped(o.calibration_yaml, default_calibration_yaml));
  if (o.model != "auto" && o.model != "ray" && o.model != "lookup")
    throw InputError("--model: expected auto, ray or lookup, got '" + o.model + "'");
  const bool ray = o.model == "ray" || (o.model == "auto" && c.has_ir_ray);
  if (ray && !c.has_ir_ray)
    throw InputError::in_file(c.source, "holds no ir_ray section to evaluate");
  const std::vector<SweepReading> sweep = read_sweep(o.sweep);
  const int rays = o.rays > 0 ? o.rays : fidelity_preset("raycast").rays_per_sensor;
  const IrEvaluation ev = ray ? evaluate_ray_model(c.ir_ray, rays, sweep, o.sweep)
                              : evaluate_lookup_model(c.ir_lookup, sweep);
  const double ratio = ev.noise_floor_counts > 0 ? ev.rms_counts / ev.noise_floor_counts : 0.0;
  if (o.json) {
    nlohmann::json per_angle = nlohmann::json::array();
    for (const auto& [deg, rms] : ev.per_angle_rms_counts)
      per_angle.push_back({{"angle_deg", deg}, {"rms_counts", rms}});
    print_json({{"model", ev.model},
                {"calibration", c.source},
                {"sweep", o.sweep},
                {"rays_per_sensor", ray ? rays : 1},
                {"rms_counts", ev.rms_counts},
                {"noise_floor_counts", ev.noise_floor_counts},
                {"ratio_to_noise_floor", ratio},
                {"per_sensor", ev.per_sensor_rms_counts},
                {"per_sensor_noise_floor_counts", ev.per_sensor_noise_floor_counts},
                {"per_angle", per_angle},
                {"per_surface", ev.per_surface_rms_counts},
                {"per_surface_noise_floor_counts", ev.per_surface_noise_floor_counts},
                {"readings", ev.readings}});
    return;
  }
  std::printf("%s model of %s on %s: RMS %.2f counts, noise floor %.2f (%.2fx)\n", ev.model.c_str(),
              c.source.c_str(), o.sweep.c_str(), ev.rms_counts, ev.noise_floor_counts, ratio);
  for (int i = 0; i < kIrSensorCount; ++i)
    std::printf("  sensor %d: %.2f (floor %.2f)\n", i, ev.per_sensor_rms_counts[i],
                ev.per_sensor_noise_floor_counts[i]);
  for (const auto& [deg, rms] : ev.per_angle_rms_counts)
    std::printf("  angle %+4ld deg: %.2f\n", deg, rms);
  for (const auto& [surface, rms] : ev.per_surface_rms_counts)
    std::printf("  surface %s: %.2f (floor %.2f)\n", surface.c_str(), rms,
                ev.per_surface_noise_floor_counts.at(surface));
}

struct EvaluateMotionOptions {
  CommonOptions common;
  std::vector<std::string> tracking;
  std::string body = "epuck";
  std::string up = "y";
  std::vector<double> horizons_s{15.0, 20.0};
  int samples = 100;
  double max_gap_s = 0.1;
};

void run_motion(const EvaluateMotionOptions& o) {
  const Scene scene = load_scene(o.common);
  warn_without_process_noise(scene);
  const auto simulator = make_simulator(scene);
  const UpAxis up = parse_up_axis(o.up);
  std::vector<RobotTrack> tracks;
  for (const std::string& file : o.tracking)
    tracks.push_back(load_robot_track(file, o.body, up, TrackingCalibration{}));
  MotionEvaluationSettings settings;
  settings.horizons_s = o.horizons_s;
  settings.samples = o.samples;
  settings.max_gap_s = o.max_gap_s;
  settings.seed = o.common.seed;
  settings.threads = o.common.threads;
  use_tracking_noise(settings, scene.calibration.spread);
  const MotionEvaluation ev =
      evaluate_motion(*simulator, tracks, scene.calibration.tracking, settings);
  if (o.common.json) {
    nlohmann::json j = settings_json(o.common, scene);
    j["fidelity"] = scene.fidelity.name;
    j["samples"] = o.samples;
    const nlohmann::json evaluation = motion_evaluation_json(ev);
    j["horizons"] = evaluation["horizons"];
    j["runs"] = evaluation["runs"];
    print_json(j);
    return;
  }
  std::printf("fidelity %s, calibration %s, %zu runs, %d rollouts each:\n",
              scene.fidelity.name.c_str(), scene.calibration.source.c_str(), o.tracking.size(),
              o.samples);
  for (const MotionHorizonSummary& h : ev.horizons)
    std::printf(
        "  at %.1f s: mean endpoint error %.4f m (RMS %.4f m); 50/90/99 %% regions hold "
        "%.2f/%.2f/%.2f, mean log score %.2f, energy score %.4f m\n",
        h.horizon_s, h.endpoint_error_m, h.endpoint_error_rms_m, h.forecast.coverage[0],
        h.forecast.coverage[1], h.forecast.coverage[2], h.forecast.mean_log_score,
        h.forecast.mean_energy_score_m);
}

struct EvaluateSpreadOptions {
  CommonOptions common;
  SpreadDataOptions data;
};

/// The spread of the calibration's fidelity on the healthy windows of recorded runs, per period.
void run_spread(const EvaluateSpreadOptions& o) {
  const Scene scene = load_scene(o.common);
  const std::vector<LabelledTrack> runs = load_spread_runs(o.data, scene.calibration.tracking);
  const SpreadCalibration& spread = scene.calibration.spread;
  if (!spread.present)
    throw InputError::in_file(scene.calibration.source, "holds no spread section to evaluate");
  const SpreadSettings settings = spread_settings(o.data, o.common, spread);
  const ProcessNoise noise = spread.process_for(scene.fidelity.preset);
  nlohmann::json periods = nlohmann::json::array();
  for (const double period : o.data.periods_s) {
    const std::vector<SpreadWindow> windows = healthy_windows(runs, {period}, o.data.max_gap_s);
    const SpreadEvaluation e = evaluate_spread(scene, noise, windows, settings);
    periods.push_back(spread_evaluation_json(e, period));
  }
  if (o.common.json) {
    nlohmann::json j = settings_json(o.common, scene);
    j["fidelity"] = scene.fidelity.name;
    j["process_noise"] = {{"wheel_gain_sd", noise.wheel_gain_sd}, {"ir_gain_sd", noise.ir_gain_sd}};
    j["periods"] = periods;
    print_json(j);
    return;
  }
  std::printf("spread of fidelity %s (calibration %s) on the healthy windows:\n",
              scene.fidelity.name.c_str(), scene.calibration.source.c_str());
  for (const auto& p : periods) {
    std::printf(
        "  %4.1f s: %3d windows, coverage of the 50/90/99%% regions %.2f/%.2f/%.2f, "
        "Mahalanobis median %.2f max %.2f, log score %.2f, energy score %.2f mm\n",
        p["period_s"].get<double>(), p["windows"].get<int>(), p["coverage_50"].get<double>(),
        p["coverage_90"].get<double>(), p["coverage_99"].get<double>(),
        p["median_mahalanobis"].get<double>(), p["max_mahalanobis"].get<double>(),
        p["mean_log_score"].get<double>(), 1e3 * p["mean_energy_score_m"].get<double>());
  }
}

void add_evaluate_verb(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("evaluate", "how well a calibration explains recorded data");
  cmd->require_subcommand(1);

  auto [ir_cmd, ir] = add_verb<EvaluateIrOptions>(
      *cmd, "ir", "RMS of a sweep's readings about the IR model, per sensor and angle", run_ir);
  ir_cmd
      ->add_option("--sweep", ir->sweep, "sweep CSV (sensor,distance_mm,angle_deg,surface,reading)")
      ->required();
  ir_cmd->add_option("--calibration", ir->calibration_yaml,
                     "calibration YAML (default: the shipped one)");
  ir_cmd->add_option("--model", ir->model, "auto (ray when the calibration has it), ray or lookup")
      ->capture_default_str();
  ir_cmd->add_option("--rays", ir->rays, "rays per sensor (default: the raycast preset's)")
      ->transform(decimal_integer(1, 64));
  add_json_option(*ir_cmd, ir->json);

  auto [sp_cmd, sp] = add_model_verb<EvaluateSpreadOptions>(
      *cmd, "spread",
      "coverage, p-values and scores of the calibration's spread on recorded runs' healthy windows",
      run_spread);
  add_spread_data_flags(*sp_cmd, sp->data, "scored");

  auto [mo_cmd, mo] =
      add_model_verb<EvaluateMotionOptions>(*cmd, "motion",
                                            "endpoint error of the predicted mean on tracked runs, "
                                            "each predicted from its tracked start",
                                            run_motion);
  mo_cmd
      ->add_option("--tracking", mo->tracking,
                   "tracked runs (Motive CSV or pose CSV), t = 0 the start")
      ->required();
  mo_cmd->add_option("--body", mo->body, "rigid body of the robot")->capture_default_str();
  mo_cmd->add_option("--up", mo->up, "Motive's up axis: y or z")->capture_default_str();
  add_list_option(*mo_cmd, "--horizons", mo->horizons_s, "horizons (s)");
  add_int_option(*mo_cmd, "--samples", mo->samples, "rollouts per prediction");
}

const bool kRegistered = register_verb(80, add_evaluate_verb);

}  // namespace evaluate_verb
}  // namespace

}  // namespace foresight::cli
