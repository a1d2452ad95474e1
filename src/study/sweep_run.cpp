// Running sweep jobs (see foresight/study/sweep_run.hpp).
#include "foresight/study/sweep_run.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "foresight/core/error.hpp"
#include "foresight/detect/detector.hpp"
#include "foresight/model/scene.hpp"
#include "foresight/rollout/simulator.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "foresight/track/tracked_pose.hpp"
#include "io/atomic_file.hpp"
#include "io/decimal_integer.hpp"
#include "io/input_file.hpp"
#include "io/interrupt_cleanup.hpp"
#include "sim/synthetic_run.hpp"
#include "study/window_json.hpp"

namespace foresight {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kMarkerName = "sweep.json";

json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

/// Largest marker or result read back, in bytes (io/input_file.hpp).
constexpr std::uint64_t kMaxJsonBytes = std::uint64_t{256} << 20;

/// The JSON a file holds; none when it cannot be read (not a regular file: a FIFO is not waited
/// on), is larger than kMaxJsonBytes or is not JSON.
std::optional<json> json_file(const std::string& path) {
  std::optional<io::InputFile> in = io::InputFile::try_open(path, io::Accept::regular_file);
  std::string text;
  if (!in || in->size_bytes() > kMaxJsonBytes || !in->read_to_end(text, kMaxJsonBytes).empty() ||
      text.size() > kMaxJsonBytes)
    return std::nullopt;
  try {
    return json::parse(text);
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

/// The spec hash a results folder's marker holds; none without a marker.
std::optional<std::string> marker_hash(const std::string& dir) {
  const std::string marker = dir + "/" + kMarkerName;
  if (!fs::exists(marker)) return std::nullopt;
  const std::optional<json> m = json_file(marker);
  if (!m || !m->is_object() || !m->contains("spec_hash") || !(*m)["spec_hash"].is_string())
    throw InputError(marker + ": not a sweep's results marker");
  return (*m)["spec_hash"].get<std::string>();
}

/// Throws InputError unless `dir` is free for the job's spec: no marker yet, or its spec's.
void check_results_dir(const std::string& dir, const SweepJob& job) {
  const std::optional<std::string> hash = marker_hash(dir);
  if (hash && *hash != job.spec_hash) {
    throw InputError(dir + ": holds the results of another sweep (spec hash " + *hash +
                     ", this one's " + job.spec_hash + "): use another results folder");
  }
}

/// Text in a registered temporary file (removed on an interrupt) made from `pattern`
/// (ending in XXXXXX); returns its path. The caller removes it and forgets it.
std::string temporary_file(std::string pattern, const std::string& content) {
  const int fd = create_temporary_file(pattern);
  if (fd < 0) throw InputError(pattern + ": cannot make a temporary file: " + std::strerror(errno));
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = errno;
      ::close(fd);
      std::error_code ec;
      fs::remove(pattern, ec);
      forget_temporary(pattern);
      throw InputError(pattern + ": cannot write: " + std::strerror(error));
    }
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  return pattern;
}

void remove_temporary(const std::string& path) {
  std::error_code ec;
  fs::remove(path, ec);
  forget_temporary(path);
}

/// Makes `dir` the results folder of the job's spec (the job has run: nothing is made for a job
/// that fails): the first job to get there places the marker, linked into place so that two
/// jobs finishing at once cannot both place one; then checks it is the job's spec's.
void mark_results_dir(const std::string& dir, const SweepJob& job, std::size_t job_count) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw InputError(dir + ": cannot make the results folder");
  const std::string marker = dir + "/" + kMarkerName;
  if (!fs::exists(marker)) {
    const std::string temporary = temporary_file(
        marker + ".XXXXXX", json{{"spec_hash", job.spec_hash}, {"jobs", job_count}}.dump() + "\n");
    const int linked = ::link(temporary.c_str(), marker.c_str());
    const int error = errno;
    remove_temporary(temporary);
    if (linked != 0 && error != EEXIST) throw InputError(marker + ": " + std::strerror(error));
  }
  check_results_dir(dir, job);
}

/// Whether `path` holds the finished result of `job`.
bool finished(const std::string& path, const SweepJob& job) {
  const std::optional<json> j = json_file(path);
  return j && j->is_object() && j->value("id", "") == job.id &&
         j->value("spec_hash", "") == job.spec_hash;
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
        temporary_file((fs::temp_directory_path() / "foresight-synthetic-XXXXXX").string(),
                       format_motive_csv(made.tracking));
    try {
      track = load_robot_track(file, request.body, UpAxis::y, calibration.tracking);
    } catch (...) {
      remove_temporary(file);
      throw;
    }
    remove_temporary(file);
    source = "synthetic " + g.fidelity + " " + format_faults(robot.faults) + " run " +
             std::to_string(g.run_seed);
  } else {
    track = load_robot_track(job.run.file, "epuck", UpAxis::y, calibration.tracking);
  }
  const DetectionRun run = detect(*model.simulator, track, settings);

  json windows = json::array();
  for (const DetectionWindow& w : run.windows) windows.push_back(sweep_window_json(w));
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
  const std::optional<json> m = json_file(dir + "/" + kMarkerName);
  return m && m->is_object() && m->contains("spec_hash") && m->contains("jobs") &&
         !m->contains("rows");
}

std::string job_result_path(const std::string& results_dir, const SweepJob& job) {
  return results_dir + "/" + job.id + ".json";
}

JobOutcome SweepRunner::run_into(const SweepJob& job, std::size_t job_count,
                                 const std::string& results_dir) {
  check_results_dir(results_dir, job);
  const std::string path = job_result_path(results_dir, job);
  if (finished(path, job)) return JobOutcome::already_done;
  if (fs::is_directory(results_dir)) require_writable(path);  // a FIFO there: refused now
  std::string result;
  try {
    result = run(job);
  } catch (const InputError& e) {
    throw InputError("job " + std::to_string(job.index) + ": " + e.what());
  }
  mark_results_dir(results_dir, job, job_count);
  write_file_atomically(path, result);
  return JobOutcome::ran;
}

std::vector<int> parse_job_indices(const std::string& text, std::size_t job_count) {
  const auto bad = [&](const std::string& why) {
    return FieldError("job", "'" + text + "': " + why);
  };
  const auto index_of = [&](const std::string& t) {
    // Strictly decimal, as the integer flags are: no sign, space or other base.
    std::int64_t v = -1;
    if (!io::parse_decimal_integer(t, 0, std::numeric_limits<std::int64_t>::max(), v))
      throw bad("not a job index (0, 1, ...)");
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
