// `foresight calibrate ir|motion`: fit models to recorded data and write a calibration YAML.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <system_error>

#include "calibrate/ir_cross_validation.hpp"
#include "calibrate/sweep_geometry.hpp"
#include "cli/verbs.hpp"
#include "detect/run_manifest.hpp"
#include "foresight/calibrate/ir_evaluation.hpp"
#include "foresight/calibrate/ir_ray_fit.hpp"
#include "foresight/calibrate/ir_sweep.hpp"
#include "foresight/calibrate/motion_fit.hpp"
#include "foresight/calibrate/refit.hpp"
#include "foresight/calibrate/spread_fit.hpp"
#include "foresight/core/error.hpp"
#include "foresight/model/arena.hpp"
#include "foresight/model/calibration.hpp"
#include "foresight/model/fidelity.hpp"
#include "foresight/model/robot_model.hpp"
#include "foresight/track/floor_track.hpp"
#include "foresight/track/onboard_log.hpp"
#include "foresight/track/tracked_pose.hpp"
#include "foresight/track/tracking_noise.hpp"
#include "io/atomic_file.hpp"
#include "io/shipped_files.hpp"
#include "study/fit_json.hpp"

namespace foresight::cli {
namespace {
namespace calibrate_verb {

/// The calibration whose other sections a fit keeps: the shipped one by default, a file, or
/// `none` (the published motor facts and nothing fitted).
Calibration base_calibration(const std::string& base) {
  if (base == "none") return Calibration{};
  return load_calibration(or_shipped(base, default_calibration_yaml));
}

/// The command lines that produced `c` once the current one has refitted some of it: the base's
/// own chain, then this command (so a file states every step that regenerates it).
std::string produced_by(const Calibration& base) {
  return base.produced_by.empty() ? command_line() : base.produced_by + " && " + command_line();
}

struct CalibrateIrOptions {
  std::vector<std::string> sweep;  ///< read in order, their readings fitted together
  std::string surface = "arena_wall";
  bool pooled = false;
  std::string model = "both";  ///< lookup, ray or both
  int rays = 0;                ///< 0: the raycast preset's
  bool cross_validate = false;
  std::string base;
  std::string out_yaml;
  bool json = false;
};

void run_ir(const CalibrateIrOptions& o) {
  require_writable(o.out_yaml);
  // Several files (the sheets' sweep and the shell's, say) are one sweep; a fit's refusal names
  // them all.
  std::vector<SweepReading> sweep;
  std::string origin;
  for (const std::string& file : o.sweep) {
    const std::vector<SweepReading> part = read_sweep(file);
    sweep.insert(sweep.end(), part.begin(), part.end());
    origin += (origin.empty() ? "" : " + ") + file;
  }
  IrRefitOptions options;
  options.surface = o.surface;
  options.pooled = o.pooled;
  options.models = parse_ir_models(o.model);
  options.rays_per_sensor = o.rays;
  IrRefit refit = refit_ir(sweep, options, base_calibration(o.base), origin);
  Calibration& c = refit.calibration;
  nlohmann::json out = ir_refit_json(refit, o.surface, o.pooled);
  std::string summary;
  if (refit.ray) {
    const IrRayFit& f = *refit.ray;
    if (o.cross_validate) {
      out["cross_validation"] =
          ir_cross_validation_json(cross_validate_ray_model(sweep, refit.ray_options, origin));
    }
    char line[300];
    std::snprintf(line, sizeof line,
                  "ray model (%d rays): residual RMS %.2f counts, noise floor %.2f",
                  refit.ray_options.rays_per_sensor, f.residual_rms_counts, f.noise_floor_counts);
    summary = line;
    const auto shell = f.per_surface.find(kEpuckShellSurface);
    if (shell != f.per_surface.end()) {
      std::snprintf(line, sizeof line,
                    "; %s reflectance %.4f +- %.4f, residual RMS %.2f counts, noise floor %.2f",
                    kEpuckShellSurface, f.model.reflectance.at(kEpuckShellSurface),
                    f.reflectance_standard_error.at(kEpuckShellSurface), shell->second.rms_counts,
                    shell->second.noise_floor_counts);
      summary += line;
    }
  }
  c.produced_by = produced_by(c);
  write_file_atomically(o.out_yaml, format_calibration_yaml(c));
  if (o.json) {
    out["model"] = o.model;
    out["sweep"] = o.sweep.front();
    out["sweeps"] = o.sweep;
    out["out"] = o.out_yaml;
    print_json(out);
  } else {
    std::printf("IR calibration from %s: %s%s%s; wrote %s\n", origin.c_str(),
                o.model != "ray" ? "lookup tables fitted" : "", o.model == "both" ? "; " : "",
                summary.c_str(), o.out_yaml.c_str());
  }
}

struct CalibrateMotionOptions {
  std::vector<std::string> tracking;
  std::vector<std::string> onboard;
  std::string body = "epuck";
  std::string up = "y";
  std::string robot_urdf;
  std::string arena_urdf;
  std::string base;
  std::string out_yaml;
  bool json = false;
};

void run_motion(const CalibrateMotionOptions& o) {
  require_writable(o.out_yaml);
  const std::vector<MotionRun> runs =
      load_motion_runs(o.tracking, o.onboard, o.body, parse_up_axis(o.up));
  const RobotModel robot = load_robot(or_shipped(o.robot_urdf, default_robot_urdf));
  const Arena arena = load_arena(or_shipped(o.arena_urdf, default_arena_urdf));
  MotionRefit refit =
      refit_motion(runs, robot, arena, base_calibration(o.base), o.tracking.front());
  const MotionFit& f = refit.fit;
  Calibration& c = refit.calibration;
  c.produced_by = produced_by(c);
  write_file_atomically(o.out_yaml, format_calibration_yaml(c));
  if (o.json) {
    nlohmann::json j = motion_fit_json(f);
    j["model"] = "motion";
    j["runs"] = o.tracking.size();
    j["out"] = o.out_yaml;
    print_json(j);
  } else {
    std::printf(
        "motion calibration from %zu runs (%d segments): wheel radii %.5f / %.5f m, "
        "separation %.5f m, lag %.4f s, pivot (%.4f, %.4f) m, wheel noise %.1f steps/s; "
        "residual RMS %.4f m, %.4f rad; wrote %s\n",
        o.tracking.size(), f.segments, f.wheels.left_wheel_radius_m, f.wheels.right_wheel_radius_m,
        f.wheels.wheel_separation_m, f.lag_time_constant_s, f.pivot.pivot_x_m, f.pivot.pivot_y_m,
        f.wheel_speed_noise_steps_s, f.residual_rms_position_m, f.residual_rms_heading_rad,
        o.out_yaml.c_str());
  }
}

struct CalibrateSpreadOptions {
  CommonOptions common;
  SpreadDataOptions data;
  double gain_time_s = 0.0;
  std::string tail_dof = "auto";
  std::string out_yaml;
};

/// --tail-dof's value: nothing for `auto`, else a plain decimal number in [0, 30].
std::optional<double> tail_dof_flag(const std::string& text) {
  if (text == "auto") return std::nullopt;
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v, std::chars_format::fixed);
  if (text.empty() || ec != std::errc() || ptr != end || !(v >= 0.0 && v <= 30.0))
    throw InputError("--tail-dof: expected auto or a decimal number in [0, 30], got '" + text +
                     "'");
  return v;
}

void run_spread(const CalibrateSpreadOptions& o) {
  const SpreadRefitOptions options{o.data.periods_s,         o.data.samples,   o.common.seed,
                                   o.common.threads,         o.data.max_gap_s, o.gain_time_s,
                                   tail_dof_flag(o.tail_dof)};
  require_writable(o.out_yaml);
  const Scene scene = load_scene(o.common);
  const std::vector<LabelledTrack> runs = load_spread_runs(o.data, scene.calibration.tracking);
  const std::string origin = o.data.runs.empty() ? o.data.repeats.front() : o.data.runs;
  SpreadRefit refit = refit_spread(scene, runs, o.data.repeats.size(), options, origin,
                                   o.data.repeats.empty() ? std::string() : o.data.repeats.front());
  Calibration& c = refit.calibration;
  c.produced_by = produced_by(c);
  write_file_atomically(o.out_yaml, format_calibration_yaml(c));
  if (o.common.json) {
    nlohmann::json j = spread_refit_json(refit, scene.fidelity);
    j["out"] = o.out_yaml;
    print_json(j);
    return;
  }
  const SpreadCalibration& spread = c.spread;
  const SpreadFit& fit = refit.fit.fit;
  const ForecastSummary& none = refit.without_process_noise.summary;
  std::printf(
      "spread of fidelity %s from %d windows: tracking noise %.3f mm, %.2f mrad; placed start "
      "%.2f mm, %.1f mrad; wheel gain sd %.4f, IR gain sd %.3f, tail dof %g; coverage of "
      "the 50/90/99%% regions %.2f/%.2f/%.2f (without process noise %.2f/%.2f/%.2f); wrote %s\n",
      scene.fidelity.name.c_str(), fit.best.summary.count, 1e3 * spread.tracking_position_sd_m,
      1e3 * spread.tracking_heading_sd_rad, 1e3 * spread.placed_start_position_sd_m,
      1e3 * spread.placed_start_heading_sd_rad, fit.best.noise.wheel_gain_sd,
      fit.best.noise.ir_gain_sd, fit.best.noise.tail_dof, fit.best.summary.coverage[0],
      fit.best.summary.coverage[1], fit.best.summary.coverage[2], none.coverage[0],
      none.coverage[1], none.coverage[2], o.out_yaml.c_str());
}

const char* const kBaseHelp =
    "calibration whose other sections are kept (default: the shipped one; none: no other fits)";

void add_calibrate_verb(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("calibrate", "fit sensor or motion models to recorded data");
  cmd->require_subcommand(1);

  auto [ir_cmd, ir] =
      add_verb<CalibrateIrOptions>(*cmd, "ir", "IR sensor models from a sweep file", run_ir);
  ir_cmd
      ->add_option("--sweep", ir->sweep,
                   "sweep CSV (sensor,distance_mm,angle_deg,surface,reading); repeat it to fit "
                   "several files as one sweep (surface epuck_shell: another e-puck's shell)")
      ->required();
  ir_cmd->add_option("--surface", ir->surface, "surface the lookup table is measured on")
      ->capture_default_str();
  ir_cmd->add_flag("--pooled", ir->pooled,
                   "one lookup table for all sensors instead of one per sensor");
  ir_cmd->add_option("--model", ir->model, "which model to fit: lookup, ray or both")
      ->capture_default_str();
  ir_cmd
      ->add_option("--rays", ir->rays,
                   "rays per sensor of the ray model (default: the raycast preset's)")
      ->transform(decimal_integer(1, 64));
  ir_cmd->add_flag(
      "--cross-validate", ir->cross_validate,
      "also fit each half of the sweep (by repeats, by cells) and score it on the other");
  ir_cmd->add_option("--calibration", ir->base, kBaseHelp);
  ir_cmd->add_option("--out", ir->out_yaml, "calibration YAML to write")->required();
  add_json_option(*ir_cmd, ir->json);

  auto [mo_cmd, mo] = add_verb<CalibrateMotionOptions>(
      *cmd, "motion", "wheel geometry, motor lag and noise, tracked pivot from tracked runs",
      run_motion);
  mo_cmd->add_option("--tracking", mo->tracking, "tracking exports (Motive CSV or pose CSV)")
      ->required();
  mo_cmd
      ->add_option("--onboard", mo->onboard, "the robot's logs of the same runs, in the same order")
      ->required();
  mo_cmd->add_option("--body", mo->body, "rigid body of the robot in the exports")
      ->capture_default_str();
  mo_cmd->add_option("--up", mo->up, "Motive's up axis: y or z")->capture_default_str();
  mo_cmd->add_option("--robot", mo->robot_urdf,
                     "robot URDF (nominal geometry; default: the shipped e-puck)");
  mo_cmd->add_option("--arena", mo->arena_urdf, "arena URDF (default: the shipped 800 mm arena)");
  mo_cmd->add_option("--calibration", mo->base, kBaseHelp);
  mo_cmd->add_option("--out", mo->out_yaml, "calibration YAML to write")->required();
  add_json_option(*mo_cmd, mo->json);

  auto [sp_cmd, sp] = add_model_verb<CalibrateSpreadOptions>(
      *cmd, "spread",
      "the fidelity's process noise, the tracking's noise and a placed start's spread, from "
      "recorded runs",
      run_spread);
  add_spread_data_flags(*sp_cmd, sp->data, "fitted");
  sp_cmd
      ->add_option("--gain-time", sp->gain_time_s,
                   "correlation time of the wheel gains' drift (s; 0: constant per rollout)")
      ->capture_default_str();
  sp_cmd
      ->add_option("--tail-dof", sp->tail_dof,
                   "degrees of freedom of the gains' Student t, in [0, 30] (0: normal), or auto: "
                   "each of 0, 1, 1.25, 1.5, 1.75, 2, 3, 5 fitted, keeping the one whose windows' "
                   "p-values are closest to uniform")
      ->capture_default_str();
  sp_cmd->add_option("--out", sp->out_yaml, "calibration YAML to write")->required();
}

const bool kRegistered = register_verb(70, add_calibrate_verb);

}  // namespace calibrate_verb
}  // namespace

}  // namespace foresight::cli
