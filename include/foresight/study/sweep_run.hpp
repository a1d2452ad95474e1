#pragma once
/// \file Running sweep jobs: each writes RESULTS/<job id>.json atomically, a finished job is not
/// run again, and a results folder belongs to one spec (RESULTS/sweep.json holds its hash).
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "foresight/export.hpp"
#include "foresight/study/sweep_plan.hpp"

namespace foresight {

class Simulator;
struct Scene;

/// What became of a job.
enum class JobOutcome {
  ran,           ///< run now; its result written
  already_done,  ///< its result was there (same spec): nothing done
};

/// Runs jobs, keeping the scenes and simulators it loaded for the next job of the same
/// fidelity and calibration (a process running many jobs loads each once).
class FORESIGHT_API SweepRunner {
 public:
  /// `threads` for each job's predictions (0: all cores); results do not depend on it.
  explicit SweepRunner(int threads);
  ~SweepRunner();
  SweepRunner(const SweepRunner&) = delete;
  SweepRunner& operator=(const SweepRunner&) = delete;

  /// The result of `job` as the JSON text of its result file: the job's id, index and spec
  /// hash, its run (source, fault label, onset) and every window's times, score, p-value,
  /// distance, Mahalanobis distance and flag. The same job gives the same bytes.
  std::string run(const SweepJob& job);

  /// Runs `job` of a sweep of `job_count` jobs into `results_dir` unless its result is already
  /// there; the folder (and its marker) is made once the job has run, so a job that fails
  /// leaves nothing behind. Throws InputError when the folder holds results of another
  /// spec (RESULTS/sweep.json), and what run() throws (a bad run file) naming the job.
  JobOutcome run_into(const SweepJob& job, std::size_t job_count, const std::string& results_dir);

 private:
  struct Loaded;
  const Loaded& loaded(const std::string& fidelity, const std::string& calibration);

  int threads_;
  std::map<std::string, std::unique_ptr<Loaded>> loaded_;
};

/// Whether `dir` is a sweep's results folder (it holds the marker of one), which no other output
/// may be written into.
FORESIGHT_API bool is_results_folder(const std::string& dir);

/// The path of a job's result in `results_dir`.
FORESIGHT_API std::string job_result_path(const std::string& results_dir, const SweepJob& job);

/// The job indices a `--job` text names: "N", "A-B" (inclusive) or a comma list of these, each
/// in [0, job_count). Throws FieldError (job) otherwise.
FORESIGHT_API std::vector<int> parse_job_indices(const std::string& text, std::size_t job_count);

}  // namespace foresight
