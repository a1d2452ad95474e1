// Running sweep jobs (see foresight/study/sweep_run.hpp).
#include "foresight/study/sweep_run.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "foresight/core/error.hpp"
#include "foresight/detect/detector.hpp"
#include "foresight/io/atomic_file.hpp"
#include "foresight/model/scene.hpp"
#include "foresight/rollout/simulator.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "foresight/sim/synthetic_run.hpp"
#include "foresight/track/tracked_pose.hpp"

namespace foresight {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kMarkerName = "sweep.json";

json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

/// The marker of a results folder: which spec its results belong to.
std::string marker_text(const SweepJob& job, std::size_t job_count) {
  return json{{"spec_hash", job.spec_hash}, {"jobs", job_count}}.dump() + "\n";
}

/// Makes `dir` the results folder of the job's spec, or checks that it is: the first job to get
/// there writes the marker (linked into place, so two jobs starting at once cannot both write
/// one), every other reads it.
void claim_results_dir(const std::string& dir, const SweepJob& job, std::size_t job_count) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw InputError(dir + ": cannot make the results folder");
  const std::string marker = dir + "/" + kMarkerName;
  if (!fs::exists(marker)) {
    // Named by the job and the process: unique among the tasks of an array on a shared folder.
    const std::string temporary = marker + ".tmp." + job.id + "." + std::to_string(::getpid());
    {
      std::ofstream out(temporary);
      out << marker_text(job, job_count);
      if (!out) throw InputError(dir + ": cannot write " + kMarkerName);
    }
    const int linked = ::link(temporary.c_str(), marker.c_str());
    const int error = errno;
    fs::remove(temporary, ec);
    if (linked != 0 && error != EEXIST) throw InputError(marker + ": " + std::strerror(error));
  }
  std::ifstream in(marker);
  std::stringstream text;
  text << in.rdbuf();
  std::string hash;
  try {
    hash = json::parse(text.str()).at("spec_hash").get<std::string>();
  } catch (const json::exception&) {
    throw InputError(marker + ": not a sweep's results marker");
  }
  if (hash != job.spec_hash) {
    throw InputError(dir + ": holds the results of another sweep (spec hash " + hash +
                     ", this one's " + job.spec_hash + "): use another results folder");
  }
}

/// Whether `path` holds the finished result of `job`.
bool finished(const std::string& path, const SweepJob& job) {
  std::ifstream in(path);
  if (!in) return false;
  std::stringstream text;
  text << in.rdbuf();
  try {
    const json j = json::parse(text.str());
    return j.at("id").get<std::string>() == job.id &&
           j.at("spec_hash").get<std::string>() == job.spec_hash;
  } catch (const json::exception&) {
    return false;  // not a result (an older, broken one): run the job again
  }
}

}  // namespace

struct SweepRunner::Loaded {
  std::shared_ptr<const Scene> scene;
  std::unique_ptr<Simulator> simulator;
};

SweepRunner::SweepRunner(int threads) : threads_(threads) {}
SweepRunner::~SweepRunner() = default;

const SweepRunner::Loaded& SweepRunner::loaded(const std::string& fidelity,
                                               const std::string& calibration) {
  std::unique_ptr<Loaded>& l = loaded_[fidelity + "\n" + calibration];
  if (!l) {
    l = std::make_unique<Loaded>();
    SceneFiles files;
    files.fidelity = fidelity;
    files.calibration_yaml = calibration;
    l->scene = std::make_shared<const Scene>(load_scene(files));
    l->simulator = make_simulator(l->scene);
  }
  return *l;
}

std::string SweepRunner::run(const SweepJob& job) {
  const Loaded& model = loaded(job.fidelity, job.calibration);
  const Calibration& calibration = model.scene->calibration;
  DetectorChoices c = detector_choices(job);
  c.threads = threads_;
  DetectorSettings settings = detector_settings(c, calibration.spread);
  settings.keep_endpoints = false;

  RobotTrack track;
  std::string source = job.run.file;
  if (job.run.synthetic) {
    // The run is made as the testbed records one, written as its Motive export and read back
    // as a recorded run is (the same reader, pivot and checks).
    const SyntheticRunSpec& g = *job.run.synthetic;
    Scene robot = *loaded(g.fidelity, job.calibration).scene;
    robot.faults = parse_faults(g.faults);
    SyntheticRunRequest request;
    request.start = Pose2{g.x_m, g.y_m, g.heading_rad};
    request.duration_s = g.duration_s;
    request.dropout_rate = g.dropout_rate;
    request.seed = g.run_seed;
    const SyntheticRun made = synthesize_run(robot, request);
    const std::string file =
        (fs::temp_directory_path() /
         ("foresight-synthetic-" + std::to_string(::getpid()) + "-" + job.id + ".tracking.csv"))
            .string();
    write_file_atomically(file, format_motive_csv(made.tracking));
    try {
      track = load_robot_track(file, request.body, UpAxis::y, calibration.tracking);
    } catch (...) {
      std::error_code ec;
      fs::remove(file, ec);
      throw;
    }
    std::error_code ec;
    fs::remove(file, ec);
    source = "synthetic " + g.fidelity + " " + format_faults(robot.faults) + " run " +
             std::to_string(g.run_seed);
  } else {
    track = load_robot_track(job.run.file, "epuck", UpAxis::y, calibration.tracking);
  }
  const DetectionRun run = detect(*model.simulator, track, settings);

  json windows = json::array();
  for (const DetectionWindow& w : run.windows) {
    if (w.skipped) {
      windows.push_back({{"t0_s", w.t0_s}, {"t1_s", w.t1_s}, {"skipped", true}});
      continue;
    }
    windows.push_back({{"t0_s", w.t0_s},
                       {"t1_s", w.t1_s},
                       {"skipped", false},
                       {"score", w.score},
                       {"p_value", w.p_value},
                       {"distance_m", w.distance_m},
                       {"mahalanobis", w.mahalanobis},
                       {"flag", w.fault}});
  }
  json group = json::array();
  for (const auto& [axis, value] : job.group) group.push_back({axis, value});
  const json result = {{"id", job.id},
                       {"index", job.index},
                       {"spec_hash", job.spec_hash},
                       {"run",
                        {{"source", source},
                         {"fault", job.run.fault},
                         {"onset_s", optional_number(job.run.onset_s)}}},
                       {"group", group},
                       {"score_name", job.score},
                       {"threshold", settings.threshold},
                       {"windows", windows},
                       {"first_alarm_s", optional_number(run.first_alarm_s)}};
  return result.dump() + "\n";
}

bool is_results_folder(const std::string& dir) {
  std::ifstream in(dir + "/" + kMarkerName);
  if (!in) return false;
  std::stringstream text;
  text << in.rdbuf();
  try {
    const json m = json::parse(text.str());
    return m.is_object() && m.contains("spec_hash") && m.contains("jobs") && !m.contains("rows");
  } catch (const json::exception&) {
    return false;
  }
}

std::string job_result_path(const std::string& results_dir, const SweepJob& job) {
  return results_dir + "/" + job.id + ".json";
}

JobOutcome SweepRunner::run_into(const SweepJob& job, std::size_t job_count,
                                 const std::string& results_dir) {
  claim_results_dir(results_dir, job, job_count);
  const std::string path = job_result_path(results_dir, job);
  if (finished(path, job)) return JobOutcome::already_done;
  std::string result;
  try {
    result = run(job);
  } catch (const InputError& e) {
    throw InputError("job " + std::to_string(job.index) + ": " + e.what());
  }
  write_file_atomically(path, result);
  return JobOutcome::ran;
}

std::vector<int> parse_job_indices(const std::string& text, std::size_t job_count) {
  const auto bad = [&](const std::string& why) {
    return FieldError("job", "'" + text + "': " + why);
  };
  const auto index_of = [&](const std::string& t) {
    std::size_t used = 0;
    long v = -1;
    try {
      v = std::stol(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (t.empty() || used != t.size() || v < 0) throw bad("not a job index (0, 1, ...)");
    if (static_cast<std::size_t>(v) >= job_count) {
      throw bad("out of range: the sweep has " + std::to_string(job_count) + " jobs (0 to " +
                std::to_string(job_count - 1) + ")");
    }
    return static_cast<int>(v);
  };
  std::vector<int> out;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    const auto dash = item.find('-', 1);
    if (dash == std::string::npos) {
      out.push_back(index_of(item));
      continue;
    }
    const int a = index_of(item.substr(0, dash)), b = index_of(item.substr(dash + 1));
    if (b < a) throw bad("a range that runs backwards");
    for (int k = a; k <= b; ++k) out.push_back(k);
  }
  if (out.empty()) throw bad("no job index");
  return out;
}

}  // namespace foresight
