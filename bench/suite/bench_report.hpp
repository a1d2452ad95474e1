#pragma once
/// \file A whole run of the speed-versus-accuracy suite and its tables: CSV, JSON and markdown.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "suite/bench_measure.hpp"

namespace foresight {

/// The machine a run was measured on.
struct MachineInfo {
  std::string cpu_model;  ///< /proc/cpuinfo `model name`; "" when unknown
  int hardware_threads = 0;
  std::array<double, 3> load_average{};  ///< /proc/loadavg (1, 5, 15 min); 0 when unknown
};

/// The machine this process runs on, as far as Linux tells.
MachineInfo machine_info();

/// A long run of a bench run, as the report lists it.
struct BenchRunInfo {
  std::string file;
  std::optional<double> onset_s;  ///< unset: a healthy run
};

/// A whole bench run.
struct BenchReport {
  std::string data_directory;
  std::string long_runs_manifest;       ///< "" when the onsets came from the file names
  std::vector<BenchRunInfo> long_runs;  ///< the long runs detection was measured on
  std::string command_line;
  BenchSettings settings;
  Pose2 speed_start;
  MachineInfo machine_before;
  MachineInfo machine_after;
  std::vector<LevelResult> levels;
  std::string scaling_level;  ///< the level the scaling was measured on ("" when not)
  std::vector<ScalingPoint> scaling;
  double wall_time_s = 0.0;
};

/// One line about a measured level, for progress logs: its name, ns per robot-step on one
/// thread, mean endpoint error and AUC (with their intervals across seeds when there are
/// several) and how long it took (or why it is not available).
std::string level_summary(const LevelResult& level);

/// A level's one-thread CPU time a robot-step as a multiple of the `minimal` level's in the same
/// report (its cost in units of the paper's model measured beside it); NaN without a `minimal`
/// row or a one-thread timing.
double cost_relative_to_minimal(const LevelResult& level, const BenchReport& report);

/// One row per level: name, axis, source, availability, the speed columns on 1 and 2 threads,
/// the cost relative to `minimal`, the seeds and the interval method, then each accuracy and
/// detection value (the means over times and periods; endpoint error, log-likelihood, coverage
/// and energy score at each time; AUC and TPR at zero FPR for each period) as three columns:
/// X (the mean over seeds), X_low and X_high (its 95 % interval; empty with one seed).
std::string bench_csv(const BenchReport& report);
/// The scaling points as CSV.
std::string scaling_csv(const BenchReport& report);
/// The report as JSON (../shared/spec/cli.md: `levels` [{fidelity, rollouts_per_s,
/// realtime_factor, endpoint_error_m, auc, ...}], each accuracy value the mean over seeds with
/// X_low and X_high, null where undefined; and every seed's measurements in full, `per_seed`).
std::string bench_json(const BenchReport& report);
/// The tables of a report as markdown: the levels (a line above them saying the seeds and the
/// interval method), then the scaling.
std::string bench_markdown(const BenchReport& report);

/// The levels of a JSON file written by bench_json (e.g. by the MuJoCo peer's program), for a
/// report to include. Throws InputError naming the file for a missing or malformed one.
std::vector<LevelResult> read_bench_levels(const std::string& json_path);

}  // namespace foresight
