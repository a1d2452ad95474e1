#pragma once
/// \file A sweep: a YAML spec of axes expanded into self-contained jobs, one JSON line each, for
/// `foresight sweep plan`; the format is docs/sweep.md. Each job runs the detector over one run
/// (recorded, or synthetic and made by the job) with one value of every axis.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "foresight/detect/detector.hpp"
#include "foresight/export.hpp"

namespace foresight {

/// Most jobs a spec may expand to (the product of its axes' lengths).
inline constexpr long kMaxSweepJobs = 100000;

/// A synthetic run a job makes before detecting on it: the robot simulated at `fidelity` with
/// `faults` from `pose` for `duration_s`, written as a Motive export and read back.
struct SyntheticRunSpec {
  std::string fidelity = "raycast";  ///< the model that stands in for the robot
  std::vector<std::string> faults;   ///< fault texts with onsets (fault.hpp), empty: healthy
  double x_m = 0.2, y_m = -0.2, heading_rad = 0.7853981633974483;  ///< the start
  double duration_s = 120.0;
  double dropout_rate = 0.0;   ///< share of tracking frames lost
  std::uint64_t run_seed = 1;  ///< the generator's seed: run k of `count` has seed k
};

/// The run one job reads.
struct SweepRun {
  std::string file;  ///< a tracking file (absolute path); empty for a synthetic run
  std::optional<SyntheticRunSpec> synthetic;
  std::optional<double> onset_s;  ///< fault onset on the run's clock; unset: a healthy run
  std::string fault = "none";     ///< the fault's label, the tables' `fault` column
};

/// One job: every axis at one value.
struct SweepJob {
  int index = 0;          ///< 0 .. jobs - 1, the line of the jobs file
  std::string id;         ///< 16 hex digits, a hash of everything the job does (not its index)
  std::string spec_hash;  ///< 16 hex digits, the same for every job of one spec
  std::string fidelity = "minimal";  ///< a preset or an absolute fidelity YAML path
  std::string calibration;           ///< an absolute calibration path; empty: the shipped one
  double period_s = 10.0;
  int samples = 100;
  int smooth_windows = 3;
  std::string score = "surprise";
  std::optional<double> false_alarm_rate_per_h;
  std::optional<double> threshold;
  std::uint64_t seed = 1;
  SweepRun run;
  /// The values of the spec's axes other than seed and run, as text in spec order: the group
  /// the job's results are pooled in (seeds and runs are its replicates).
  std::vector<std::pair<std::string, std::string>> group;
};

/// An expanded spec.
struct SweepPlan {
  std::string name;
  std::string spec_hash;
  std::vector<SweepJob> jobs;
};

/// What the job asks of the detector (its period, samples, smoothing, score, threshold or rate,
/// seed); the threads are the runner's.
FORESIGHT_API DetectorChoices detector_choices(const SweepJob& job);

/// Expands the spec at `spec_path` (paths in it relative to its folder). Throws InputError
/// `file:line: what` for bad YAML, an unknown key or axis, an empty axis, a bad value, a
/// product of more than kMaxSweepJobs jobs, or a manifest or file that cannot be read.
FORESIGHT_API SweepPlan plan_sweep(const std::string& spec_path);

/// The jobs file: one JSON object a line, in index order.
FORESIGHT_API std::string jobs_jsonl(const SweepPlan& plan);

/// Reads a jobs file written by jobs_jsonl. Throws InputError `file:line: what` for a line that
/// is not such a job (or whose id does not match its content), jobs of different specs, indices
/// out of order, or no jobs.
FORESIGHT_API std::vector<SweepJob> read_jobs(const std::string& path);

/// The jobs `choose` picks of a jobs file: it is given the number of jobs in the file and
/// returns indices (each in [0, count)), which are parsed and checked as read_jobs checks every
/// line; the other lines are only counted. Throws what read_jobs throws for the lines parsed,
/// and what `choose` throws.
FORESIGHT_API std::vector<SweepJob> read_jobs(
    const std::string& path, const std::function<std::vector<int>(std::size_t)>& choose);

}  // namespace foresight
