// foresight_mujoco_peer: the MuJoCo peer's rows of the speed-versus-accuracy table. Measures, in
// one run and with the same settings, foresight's `dynamic` preset and the MuJoCo peer
// (mujoco_peer.hpp) at equal rays per sensor, and writes them as a bench JSON file that
// `foresight bench --peer FILE` includes in its table.
//   foresight_mujoco_peer --data DIR --out peer.json [--rays 7] [--samples 100] ...
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "foresight/core/error.hpp"
#include "foresight/io/atomic_file.hpp"
#include "foresight/model/scene.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "foresight/track/floor_track.hpp"
#include "peer/mujoco_peer.hpp"
#include "suite/bench_report.hpp"
#include "suite/bench_suite.hpp"

namespace {

using namespace foresight;

struct PeerOptions {
  std::string data_dir;
  std::string runs;
  std::string out_json;
  std::string calibration_yaml;
  std::string body = "epuck";
  std::string up = "y";
  int rays = 7;
  int wall_segments = bench::MujocoPeerSettings{}.wall_segments;
  bool no_detection = false;
  std::vector<int> speed_threads{1, 2};
  BenchSettings settings;
};

void run(PeerOptions& o) {
  BenchSettings& st = o.settings;
  st.speed_threads = o.speed_threads;
  st.measure_detection = !o.no_detection;
  validate(st);
  require_writable(o.out_json);
  SceneFiles files;
  files.calibration_yaml = o.calibration_yaml;
  files.fidelity = "dynamic";
  Scene scene = load_scene(files);
  apply_spread(st, scene.calibration.spread);
  validate(st);
  scene.fidelity.rays_per_sensor = o.rays;
  const std::string suffix = " rays_per_sensor=" + std::to_string(o.rays);
  scene.fidelity.name = "dynamic" + suffix;
  const BenchData data =
      load_bench_data(o.data_dir, o.body, parse_up_axis(o.up), scene.calibration.tracking, o.runs);

  const auto t0 = std::chrono::steady_clock::now();
  BenchReport report = begin_bench_report(data, st);
  report.command_line = "foresight_mujoco_peer";
  const std::string source =
      "foresight_mujoco_peer (MuJoCo " + bench::MujocoPeer::mujoco_version() + ")";

  // Ours: the dynamic preset at the peer's rays, timed in this same run.
  const BenchLevel ours{"dynamic" + suffix + " (peer run)", "peer", scene.fidelity};
  try {
    const auto simulator = make_simulator(scene);
    report.levels.push_back(measure_level(ours, *simulator, data, st));
  } catch (const InputError& e) {
    report.levels.push_back(unavailable_level(ours, e.what()));
  }
  report.levels.back().source = source;
  std::fprintf(stderr, "peer: %s\n", level_summary(report.levels.back()).c_str());

  // The peer: the same scene in MuJoCo.
  Fidelity peer_fidelity = scene.fidelity;
  peer_fidelity.name = "mujoco_peer" + suffix;
  const BenchLevel peer_level{peer_fidelity.name, "peer", peer_fidelity};
  try {
    bench::MujocoPeerSettings ps;
    ps.rays_per_sensor = o.rays;
    ps.wall_segments = o.wall_segments;
    const bench::MujocoPeer peer(scene, ps);
    report.levels.push_back(measure_level(peer_level, peer, data, st));
  } catch (const InputError& e) {
    report.levels.push_back(unavailable_level(peer_level, e.what()));
  }
  report.levels.back().source = source;
  std::fprintf(stderr, "peer: %s\n", level_summary(report.levels.back()).c_str());

  report.machine_after = machine_info();
  report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_file_atomically(o.out_json, bench_json(report));
  std::cout << bench_markdown(report);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "The MuJoCo peer's rows of the speed-versus-accuracy table (foresight bench --peer)");
  PeerOptions o;
  app.option_defaults()->always_capture_default();  // --help shows each option's default
  app.add_option("--data", o.data_dir, "data directory laid out like shared/data/recorded")
      ->required();
  app.add_option("--runs", o.runs,
                 "manifest of the long runs (file,fault_onset_s[,fault]) instead of DIR/long/");
  app.add_option("--out", o.out_json, "bench JSON to write")->required();
  app.add_option("--calibration", o.calibration_yaml, "calibration YAML with an ir_ray section");
  app.add_option("--rays", o.rays, "rays per sensor of both")->check(CLI::Range(1, 64));
  app.add_option("--wall-segments", o.wall_segments, "boxes of the peer's wall");
  app.add_option("--body", o.body, "rigid body of the robot in Motive exports");
  app.add_option("--up", o.up, "Motive's up axis: y or z");
  app.add_option("--seed", o.settings.seed, "first seed (speed: this one)");
  app.add_option("--seeds", o.settings.seeds, "seeds of the accuracy and detection measurements");
  app.add_option("--speed-samples", o.settings.speed_samples, "rollouts of each speed measurement");
  app.add_option("--speed-horizon", o.settings.speed_horizon_s,
                 "horizon of each speed measurement (s)");
  app.add_option("--threads-list", o.speed_threads, "thread counts")->delimiter(',');
  app.add_option("--min-timing", o.settings.min_timing_s,
                 "each speed measurement repeats this long (s)");
  app.add_option("--samples", o.settings.accuracy_samples, "rollouts of the repeats' predictions");
  app.add_option("--detection-samples", o.settings.detection_samples,
                 "rollouts per detector window");
  app.add_option("--preset-budget", o.settings.preset_budget_s,
                 "CPU seconds each of the two rows may spend (0: no limit)");
  app.add_flag("--no-detection", o.no_detection, "skip the detection columns");
  CLI11_PARSE(app, argc, argv);
  try {
    run(o);
  } catch (const InputError& e) {
    std::fprintf(stderr, "foresight_mujoco_peer: %s\n", e.what());
    return 2;
  }
  return 0;
}
