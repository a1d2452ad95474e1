// The whole suite (see suite/bench_suite.hpp).
#include "suite/bench_suite.hpp"

#include <chrono>
#include <memory>

#include "foresight/core/error.hpp"
#include "foresight/sim/make_simulator.hpp"

namespace foresight {

BenchReport begin_bench_report(const BenchData& data, const BenchSettings& settings) {
  validate(settings);
  BenchReport report;
  report.data_directory = data.directory;
  report.long_runs_manifest = data.manifest;
  for (const BenchRun& run : data.long_runs)
    report.long_runs.push_back({run.track.source, run.onset_s});
  report.settings = settings;
  report.speed_start = data.repeats.empty() ? Pose2{} : repeats_start(data, settings.max_gap_s);
  report.machine_before = machine_info();
  return report;
}

BenchReport run_bench_suite(const Scene& base, const std::vector<BenchLevel>& levels,
                            const BenchData& data, const BenchSettings& settings,
                            const std::string& scaling_level,
                            const std::function<void(const LevelResult&)>& on_level) {
  const auto t0 = std::chrono::steady_clock::now();
  BenchReport report = begin_bench_report(data, settings);
  for (const BenchLevel& level : levels) {
    Scene scene = base;
    scene.fidelity = level.fidelity;
    std::unique_ptr<Simulator> simulator;
    try {
      simulator = make_simulator(scene);
    } catch (const InputError& e) {
      report.levels.push_back(unavailable_level(level, e.what()));
      if (on_level) on_level(report.levels.back());
      continue;
    }
    report.levels.push_back(measure_level(level, *simulator, data, settings));
    if (on_level) on_level(report.levels.back());
    if (level.name == scaling_level) {
      report.scaling_level = level.name;
      report.scaling = measure_scaling(*simulator, report.speed_start, settings);
    }
  }
  report.machine_after = machine_info();
  report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace foresight
