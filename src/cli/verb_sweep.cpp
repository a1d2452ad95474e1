// `foresight sweep plan|run|merge`: studies of many jobs, on GNU parallel, Slurm or one process
// (docs/sweep.md).
#include <cstdio>
#include <cstdlib>

#include "cli/detect_shared.hpp"
#include "cli/verbs.hpp"
#include "foresight/study/sweep_plan.hpp"
#include "foresight/study/sweep_run.hpp"
#include "io/atomic_file.hpp"
#include "io/interrupt_cleanup.hpp"
#include "study/sweep_merge.hpp"

namespace foresight::cli {
namespace {
namespace sweep_verb {

struct PlanOptions {
  std::string spec;
  std::string out;
  bool json = false;
};

struct RunOptions {
  std::string jobs;
  std::string results;
  std::string job;
  bool all = false;
  int chunk = 1;
  int threads = 1;
  bool json = false;
};

struct MergeOptions {
  std::string results;
  std::string out;
  int resamples = 2000;
  bool json = false;
};

void run_plan(const PlanOptions& o) {
  require_writable(o.out);
  const SweepPlan plan = plan_sweep(o.spec);
  write_file_atomically(o.out, jobs_jsonl(plan));
  if (o.json) {
    print_json({{"sweep", plan.name},
                {"jobs", plan.jobs.size()},
                {"spec_hash", plan.spec_hash},
                {"out", o.out}});
  } else {
    std::printf("%zu jobs of sweep %s (spec hash %s) in %s\n", plan.jobs.size(), plan.name.c_str(),
                plan.spec_hash.c_str(), o.out.c_str());
  }
}

/// The jobs this invocation runs: --job, else --all, else the Slurm array task's; with --chunk
/// K the index named is a chunk of K jobs.
std::vector<int> chosen_jobs(const RunOptions& o, std::size_t job_count) {
  if (!o.job.empty() && o.all) throw InputError("--job and --all: give one");
  if (o.all) {
    std::vector<int> every(job_count);
    for (std::size_t k = 0; k < job_count; ++k) every[k] = static_cast<int>(k);
    return every;
  }
  std::string text = o.job;
  if (text.empty()) {
    const char* task = std::getenv("SLURM_ARRAY_TASK_ID");
    if (!task || !*task) {
      throw InputError(
          "--job: give --job N or --all, or run in a Slurm array "
          "(SLURM_ARRAY_TASK_ID)");
    }
    text = task;
  }
  if (o.chunk < 1) throw InputError("--chunk: must be at least 1");
  const std::size_t chunks =
      (job_count + static_cast<std::size_t>(o.chunk) - 1) / static_cast<std::size_t>(o.chunk);
  std::vector<int> out;
  try {
    for (const int c : parse_job_indices(text, o.chunk == 1 ? job_count : chunks)) {
      for (int k = c * o.chunk; k < (c + 1) * o.chunk && k < static_cast<int>(job_count); ++k)
        out.push_back(k);
    }
  } catch (const FieldError& e) {
    throw InputError(std::string(o.job.empty() ? "SLURM_ARRAY_TASK_ID" : "--job") + ": " +
                     e.problem() +
                     (o.chunk == 1 ? "" : " (chunks of " + std::to_string(o.chunk) + " jobs)"));
  }
  return out;
}

void run_run(const RunOptions& o) {
  std::size_t job_count = 0;
  const std::vector<SweepJob> jobs = read_jobs(o.jobs, [&](std::size_t count) {
    job_count = count;
    return chosen_jobs(o, count);
  });
  require_writable_directory(o.results);
  SweepRunner runner(o.threads);
  std::vector<int> ran, done;
  for (const SweepJob& job : jobs) {
    resume_interrupts();  // a signal between jobs (or during one) ends the run as elsewhere
    const JobOutcome outcome = runner.run_into(job, job_count, o.results);
    (outcome == JobOutcome::ran ? ran : done).push_back(job.index);
  }
  if (o.json) {
    print_json({{"ran", ran}, {"already_done", done}, {"results", o.results}});
  } else {
    std::printf("ran %zu job%s, %zu already done, results in %s\n", ran.size(),
                ran.size() == 1 ? "" : "s", done.size(), o.results.c_str());
  }
}

void run_merge(const MergeOptions& o) {
  if (o.resamples < 100 || o.resamples > 1000000)
    throw InputError("--resamples: must be in [100, 1000000]");
  require_writable_directory(o.out);
  if (is_results_folder(o.out))
    throw InputError("--out: " + o.out +
                     " is a sweep's results folder: write the tables elsewhere");
  const SweepTables tables = merge_sweep(o.results, o.resamples);
  // The tables and the figure appear together, in a folder made only then, or not at all.
  StagedOutputs outputs;
  const std::string staged = outputs.directory(o.out);
  const std::string json_text = sweep_json(tables);
  std::vector<std::string> written;
  for (const auto& [ext, text] : {std::pair<std::string, std::string>{".csv", sweep_csv(tables)},
                                  {".md", sweep_markdown(tables)},
                                  {".json", json_text}}) {
    write_file_atomically(staged + "/sweep" + ext, text);
    written.push_back(o.out + "/sweep" + ext);
  }
  const std::vector<std::string> figures =
      write_figures("sweep", nlohmann::json::parse(json_text), o.out, outputs);
  outputs.commit();
  written.insert(written.end(), figures.begin(), figures.end());
  if (o.json) {
    nlohmann::json j = nlohmann::json::parse(json_text);
    j["written"] = written;
    print_json(j);
  } else {
    std::fputs(sweep_markdown(tables).c_str(), stdout);
    for (const std::string& f : written) std::printf("wrote %s\n", f.c_str());
  }
}

void add_sweep_verb(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "sweep", "studies of many jobs: plan them from a spec, run them anywhere, merge the results");
  cmd->require_subcommand(1);

  auto [plan_cmd, plan] = add_verb<PlanOptions>(
      *cmd, "plan", "expand a sweep spec (docs/sweep.md) into a jobs file, one job a line",
      run_plan);
  plan_cmd->add_option("spec", plan->spec, "the sweep spec (YAML)")->required();
  plan_cmd->add_option("--out", plan->out, "the jobs file to write (JSON Lines)")->required();
  add_json_option(*plan_cmd, plan->json);

  auto [run_cmd, run] = add_verb<RunOptions>(
      *cmd, "run",
      "run jobs of a jobs file, each into RESULTS/<job id>.json (a finished job is not run again)",
      run_run);
  run_cmd->add_option("jobs", run->jobs, "the jobs file (sweep plan --out)")->required();
  run_cmd->add_option("--results", run->results, "the results folder")->required();
  run_cmd->add_option("--job", run->job,
                      "the job(s) to run: N, A-B or a comma list, counting from 0 (default: "
                      "$SLURM_ARRAY_TASK_ID)");
  run_cmd->add_flag("--all", run->all, "run every job, one after another, in this process");
  add_ranged_option(*run_cmd, "--chunk", run->chunk,
                    "the index names a chunk of K consecutive jobs (one Slurm task or one "
                    "parallel slot runs K jobs)",
                    1, 1000000);
  add_threads_option(*run_cmd, run->threads,
                     "threads per job (default 1: the engines run a job per core)");
  add_json_option(*run_cmd, run->json);

  auto [merge_cmd, merge] = add_verb<MergeOptions>(
      *cmd, "merge",
      "tables (CSV, Markdown, JSON) and a figure with 95 % bootstrap intervals from the results",
      run_merge);
  merge_cmd->add_option("results", merge->results, "the results folder")->required();
  merge_cmd->add_option("--out", merge->out, "folder for the tables and figure")->required();
  add_ranged_option(*merge_cmd, "--resamples", merge->resamples, "bootstrap resamples", 100,
                    1000000);
  add_json_option(*merge_cmd, merge->json);
}

const bool kRegistered = register_verb(95, add_sweep_verb);

}  // namespace sweep_verb
}  // namespace
}  // namespace foresight::cli
