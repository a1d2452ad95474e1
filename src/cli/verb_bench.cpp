// `foresight bench`: the speed-versus-accuracy suite (bench/suite/bench_measure.hpp) over every
// fidelity level, against a recorded data directory; CSV, JSON, markdown and a Pareto figure.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

#include "cli/plotting.hpp"
#include "cli/verbs.hpp"
#include "foresight/core/error.hpp"
#include "foresight/rollout/simulator.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "foresight/track/floor_track.hpp"
#include "io/atomic_file.hpp"
#include "io/shipped_files.hpp"
#include "suite/bench_suite.hpp"

namespace foresight::cli {
namespace {
namespace bench_verb {

struct BenchOptions {
  CommonOptions common;
  std::string data_dir;
  std::string runs;  ///< manifest of the long runs ("": DIR/long/, onsets from file names)
  std::string out_dir;
  std::string levels = "all";
  std::string scaling = "minimal";
  std::vector<std::string> peers;
  std::string body = "epuck";
  std::string up = "y";
  std::vector<int> speed_threads{1, 2};
  std::vector<double> times_s{5.0, 10.0, 15.0, 20.0};
  std::vector<double> periods_s{5.0, 10.0, 15.0};
  bool no_detection = false;
  bool no_figure = false;
  int seeds = BenchSettings{}.seeds;
  std::optional<double> position_noise_m;
  BenchSettings settings;
};

/// Draws the Pareto figure with scripts/plot_bench.py (python3-matplotlib) into `out_dir`;
/// false (with a message on stderr) when it could not be drawn.
bool draw_figure(const std::string& json_path, const std::string& out_dir) {
  const std::string script = shipped_path("scripts/plot_bench.py");
  const std::string png = (std::filesystem::path(out_dir) / "pareto.png").string();
  std::string python;
  try {
    python = plotting_python();
  } catch (const InputError& e) {
    std::fprintf(stderr, "foresight bench: the Pareto figure was not drawn: %s\n", e.what());
    return false;
  }
  const int rc = run_program({python, script, "--json", json_path, "--out", png}, false);
  if (rc == 0) return true;
  std::fprintf(stderr,
               "foresight bench: the Pareto figure was not drawn (%s %s exited with %d; it needs "
               "python3-matplotlib)\n",
               python.c_str(), script.c_str(), rc);
  return false;
}

void run(BenchOptions& o) {
  namespace fs = std::filesystem;
  BenchSettings& st = o.settings;
  st.speed_threads = o.speed_threads;
  st.endpoint_times_s = o.times_s;
  st.detection_periods_s = o.periods_s;
  st.measure_detection = !o.no_detection;
  st.seed = o.common.seed;
  st.seeds = o.seeds;
  st.accuracy_threads = o.common.threads;
  validate(st);
  const std::vector<BenchLevel> levels = select_bench_levels(o.levels);
  std::error_code ec;
  if (fs::exists(o.out_dir, ec) && !fs::is_directory(o.out_dir, ec))
    throw InputError::in_file(o.out_dir, "--out: not a directory");
  const fs::path out(o.out_dir);
  std::vector<LevelResult> peer_levels;
  for (const std::string& p : o.peers)
    for (LevelResult& l : read_bench_levels(p)) peer_levels.push_back(std::move(l));

  CommonOptions base = o.common;
  base.fidelity = "minimal";
  const Scene base_scene = load_scene(base);
  // The tracking's noise and a placed start's spread: the calibration's, unless given.
  apply_spread(st, base_scene.calibration.spread);
  if (o.position_noise_m) st.position_noise_m = *o.position_noise_m;
  validate(st);
  const BenchData data = load_bench_data(o.data_dir, o.body, parse_up_axis(o.up),
                                         base_scene.calibration.tracking, o.runs);
  if (data.manifest.empty() && !data.long_runs.empty() && st.measure_detection)
    std::fprintf(stderr,
                 "foresight bench: the fault onsets of the %zu long run%s are taken from their "
                 "file names in %s (fault_at_<N>s; any other name is a healthy run); --runs "
                 "MANIFEST.csv gives them instead\n",
                 data.long_runs.size(), data.long_runs.size() == 1 ? "" : "s",
                 (std::filesystem::path(o.data_dir) / "long").c_str());
  // Everything is written into a staged directory and appears in --out together at the end.
  StagedOutputs out_dir;
  const fs::path staged(out_dir.directory(o.out_dir));

  BenchReport report = run_bench_suite(
      base_scene, levels, data, st, o.scaling,
      [](const LevelResult& r) { std::fprintf(stderr, "bench: %s\n", level_summary(r).c_str()); });
  report.data_directory = o.data_dir;
  report.command_line = command_line();
  for (LevelResult& l : peer_levels) report.levels.push_back(std::move(l));

  StagedOutputs files;
  files.file((staged / "bench.csv").string(), bench_csv(report));
  files.file((staged / "scaling.csv").string(), scaling_csv(report));
  files.file((staged / "bench.md").string(), bench_markdown(report));
  files.file((staged / "bench.json").string(), bench_json(report));
  files.commit();  // into the staged directory, which is still hidden
  const bool figure_drawn =
      !o.no_figure && draw_figure((staged / "bench.json").string(), staged.string());
  const bool reliability_drawn = figure_drawn && fs::exists(staged / "reliability.png", ec);
  out_dir.commit();  // the directory's files into --out
  const std::string json_path = (out / "bench.json").string();
  const std::string figure = figure_drawn ? (out / "pareto.png").string() : "";
  const std::string reliability = (out / "reliability.png").string();

  if (o.common.json) {
    nlohmann::json j = nlohmann::json::parse(bench_json(report));
    j["settings"]["robot"] = base_scene.robot.source;
    j["settings"]["arena"] = base_scene.arena.source;
    j["settings"]["calibration"] = base_scene.calibration.source;
    j["outputs"] = {{"csv", (out / "bench.csv").string()},
                    {"scaling_csv", (out / "scaling.csv").string()},
                    {"markdown", (out / "bench.md").string()},
                    {"json", json_path},
                    {"figure", figure.empty() ? nlohmann::json(nullptr) : nlohmann::json(figure)},
                    {"reliability_figure",
                     reliability_drawn ? nlohmann::json(reliability) : nlohmann::json(nullptr)}};
    print_json(j);
  } else {
    std::cout << bench_markdown(report);
    std::cout << "\nwritten to " << o.out_dir << " in " << report.wall_time_s << " s\n";
  }
}

void add_bench_verb(CLI::App& app) {
  auto [cmd, o] = add_verb<BenchOptions>(
      app, "bench", "the speed-versus-accuracy suite over every fidelity level", run);
  cmd->add_option("--data", o->data_dir,
                  "data directory laid out like shared/data/recorded (repeats/, long/); its "
                  "long runs' onsets come from their file names (fault_at_<N>s) unless --runs")
      ->required();
  cmd->add_option("--runs", o->runs,
                  "manifest of the long runs for detection (file,fault_onset_s[,fault], as roc "
                  "--runs; - for stdin): replaces DIR/long/ and its file names' onsets");
  cmd->add_option("--out", o->out_dir,
                  "directory for bench.csv, bench.json, bench.md, scaling.csv, pareto.png")
      ->required();
  cmd->add_option("--robot", o->common.robot_urdf, "robot URDF (default: the shipped e-puck)");
  cmd->add_option("--arena", o->common.arena_urdf,
                  "arena URDF (default: the shipped 800 mm arena)");
  cmd->add_option("--calibration", o->common.calibration_yaml,
                  "calibration YAML (default: the shipped one)");
  add_seed_option(*cmd, o->common.seed,
                  "first seed: accuracy and detection use seeds S..S+N-1, speed seed S");
  add_int_option(*cmd, "--seeds", o->seeds,
                 "seeds N of the accuracy and detection measurements: each value is their mean "
                 "with its 95 % Student-t interval across the seeds");
  add_threads_option(*cmd, o->common.threads, "threads of the accuracy predictions (0: all cores)");
  add_json_option(*cmd, o->common.json);
  cmd->add_option("--levels", o->levels, "comma-separated level names, or all")
      ->capture_default_str();
  cmd->add_option("--scaling", o->scaling,
                  "level whose cost against samples, horizon and threads is measured "
                  "(none: skip)")
      ->capture_default_str();
  cmd->add_option("--peer", o->peers,
                  "bench JSON of a peer's program (foresight_mujoco_peer) to include");
  cmd->add_option("--body", o->body, "rigid body of the robot in Motive exports")
      ->capture_default_str();
  cmd->add_option("--up", o->up, "Motive's up axis: y or z")->capture_default_str();
  add_int_option(*cmd, "--speed-samples", o->settings.speed_samples,
                 "rollouts of each speed measurement");
  cmd->add_option("--speed-horizon", o->settings.speed_horizon_s,
                  "horizon of each speed measurement (s)")
      ->capture_default_str();
  add_list_option(*cmd, "--threads-list", o->speed_threads,
                  "thread counts the speed is measured on")
      ->transform(decimal_integer(0, 1024));
  cmd->add_option("--min-timing", o->settings.min_timing_s,
                  "each speed measurement repeats for at least this (s)")
      ->capture_default_str();
  add_int_option(*cmd, "--samples", o->settings.accuracy_samples,
                 "rollouts of the repeats' predictions");
  add_list_option(*cmd, "--times", o->times_s, "times of the endpoint accuracy (s)");
  add_int_option(*cmd, "--detection-samples", o->settings.detection_samples,
                 "rollouts per detector window");
  add_list_option(*cmd, "--periods", o->periods_s, "detector periods (s)");
  add_int_option(*cmd, "--smooth", o->settings.smooth_windows, "detector moving-average windows");
  cmd->add_option("--max-gap", o->settings.max_gap_s, "longest tracking gap bridged (s)")
      ->capture_default_str();
  cmd->add_option("--position-noise", o->position_noise_m,
                  "tracking position noise sigma (m; default: the calibration's)");
  cmd->add_option(
         "--level-budget", o->settings.level_budget_s,
         "CPU seconds each level may spend; a slow level's samples are scaled down (0: no limit)")
      ->capture_default_str();
  cmd->add_option("--preset-budget", o->settings.preset_budget_s,
                  "CPU seconds each preset (and peer) may spend (0: no limit)")
      ->capture_default_str();
  cmd->add_flag("--no-detection", o->no_detection, "skip the detection columns (the long runs)");
  cmd->add_flag("--no-figure", o->no_figure, "do not draw pareto.png");
}

const bool kRegistered = register_verb(90, add_bench_verb);

}  // namespace bench_verb
}  // namespace
}  // namespace foresight::cli
