// Expanding a sweep spec into jobs, and the jobs file (see foresight/study/sweep_plan.hpp).
#include "foresight/study/sweep_plan.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "core/hash.hpp"
#include "core/rng.hpp"
#include "detect/run_manifest.hpp"
#include "foresight/control/fault.hpp"
#include "foresight/core/error.hpp"
#include "foresight/detect/detector.hpp"
#include "foresight/model/calibration.hpp"
#include "foresight/model/fidelity.hpp"
#include "foresight/model/scene.hpp"
#include "foresight/rollout/simulator.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "foresight/track/tracked_pose.hpp"
#include "io/atomic_file.hpp"
#include "io/shipped_files.hpp"
#include "io/text_input.hpp"
#include "io/yaml_map.hpp"

namespace foresight {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

/// The random stream of a synthetic run's seed that its start is drawn from (disc starts).
constexpr std::uint64_t kStartStream = 7;

/// The axes a spec may hold, in the order docs/sweep.md lists them.
const std::vector<std::string> kAxes = {"fidelity",
                                        "calibration",
                                        "period_s",
                                        "samples",
                                        "smooth_windows",
                                        "score",
                                        "false_alarm_rate_per_h",
                                        "threshold",
                                        "seed",
                                        "run"};

/// A path of the spec made absolute (relative ones are taken from the spec's folder).
std::string spec_path_of(const std::string& text, const fs::path& dir) {
  const fs::path p(text);
  return (p.is_absolute() ? p : fs::absolute(dir / p)).lexically_normal().string();
}

/// A fidelity as a job holds it: a preset's name, or a fidelity file's absolute path (a value
/// with a '/' or a YAML extension).
std::string fidelity_of(const std::string& text, const fs::path& dir) {
  const std::string ext = fs::path(text).extension().string();
  const bool file = text.find('/') != std::string::npos || ext == ".yaml" || ext == ".yml";
  return file ? spec_path_of(text, dir) : text;
}

/// Throws InputError (at `where`) unless `path` is a regular file.
void require_file(const std::string& path, const std::string& where) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(where + ": " + path + ": no such file");
}

/// Throws InputError (at `where`) if `text`, which the tables or a path will show, holds a line
/// break or another control character (it would break sweep.md's rows).
void require_printable(const std::string& text, const std::string& where, const std::string& what) {
  if (std::any_of(text.begin(), text.end(),
                  [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
    throw InputError(where + ": " + what + " holds a line break or another control character");
}

/// The scalar text of an axis value; refuses anything else.
std::string scalar_text(const YAML::Node& n, const io::YamlMap& spec, const std::string& axis) {
  if (!n.IsScalar() || n.Scalar().empty()) {
    throw InputError(spec.where(n) + ": axis " + axis + ": expected a value, got " +
                     (n.IsMap()        ? "a mapping"
                      : n.IsSequence() ? "a sequence"
                                       : "nothing"));
  }
  require_printable(n.Scalar(), spec.where(n), "axis " + axis + ": the value");
  return n.Scalar();
}

double number_of(const YAML::Node& n, const io::YamlMap& spec, const std::string& axis) {
  const std::string text = scalar_text(n, spec, axis);
  std::size_t used = 0;
  double v = NAN;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v))
    throw InputError(spec.where(n) + ": axis " + axis + ": '" + text + "' is not a finite number");
  return v;
}

long integer_of(const YAML::Node& n, const io::YamlMap& spec, const std::string& axis, long lo,
                long hi) {
  const double v = number_of(n, spec, axis);
  if (v != std::floor(v) || v < double(lo) || v > double(hi)) {
    throw InputError(spec.where(n) + ": axis " + axis + ": '" + n.Scalar() +
                     "' is not a whole number in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  }
  return static_cast<long>(v);
}

/// The onset of a fault text ("left=0.85@60": 60); none without '@'.
std::optional<double> onset_of(const std::string& fault_text) {
  std::optional<double> first;
  for (const Fault& f : parse_faults(fault_text).list)
    if (!first || f.onset_s < *first) first = f.onset_s;
  return first;
}

/// The time each recorded run is tracked over (first to last frame), in s, by file.
using RunSpans = std::map<std::string, double>;

/// Throws InputError (at `where`) unless `file` reads as a recorded run, as a job reads it (the
/// robot's body "epuck"): a run that a job would refuse is refused when the sweep is planned.
/// Records its span in `spans`.
void check_recorded_run(const std::string& file, const std::string& where, RunSpans& spans) {
  if (spans.count(file) != 0) return;
  try {
    const RobotTrack track = load_robot_track(file, "epuck", UpAxis::y, TrackingCalibration{});
    spans[file] = track.t_s.back() - track.t_s.front();
  } catch (const InputError& e) {
    throw InputError(where + ": run: " + e.what());
  }
}

/// Throws InputError (at `where`) unless a job can make the synthetic runs `runs`: their faults
/// fit the robot and each start is one the robot can start from, as the job checks them.
void check_synthetic_runs(const std::vector<SweepRun>& runs, const std::string& where) {
  const SyntheticRunSpec& s = *runs.front().synthetic;
  SceneFiles files;
  files.fidelity = s.fidelity;
  try {
    Scene robot = load_scene(files);
    robot.faults = parse_faults(s.faults);
    const std::unique_ptr<Simulator> simulator =
        make_simulator(std::make_shared<const Scene>(std::move(robot)));
    for (const SweepRun& r : runs)
      simulator->check_start(Pose2{r.synthetic->x_m, r.synthetic->y_m, r.synthetic->heading_rad});
  } catch (const InputError& e) {  // FieldError too (a fault the robot has no part for)
    throw InputError(where + ": synthetic run: " + e.what());
  }
}

/// The runs of one item of the run axis: a file, {file, fault_onset_s, fault}, {manifest} or
/// {synthetic: {...}}.
std::vector<SweepRun> runs_of(const YAML::Node& item, const io::YamlMap& spec, const fs::path& dir,
                              RunSpans& spans) {
  if (item.IsScalar()) {
    SweepRun r;
    r.file = spec_path_of(scalar_text(item, spec, "run"), dir);
    require_file(r.file, spec.where(item));
    check_recorded_run(r.file, spec.where(item), spans);
    return {r};
  }
  io::YamlMap m(item, spec.file(), "a run");
  std::vector<SweepRun> runs;
  if (m.has("manifest")) {
    const std::string manifest = spec_path_of(m.text("manifest", ""), dir);
    for (const ManifestRun& mr : read_run_manifest(manifest)) {
      SweepRun r;
      r.file = mr.file;
      r.onset_s = mr.onset_s;
      r.fault = mr.fault;
      check_recorded_run(r.file, manifest + ":" + std::to_string(mr.line), spans);
      runs.push_back(r);
    }
  } else if (m.has("file")) {
    SweepRun r;
    r.file = spec_path_of(m.text("file", ""), dir);
    require_file(r.file, spec.where(item));
    check_recorded_run(r.file, spec.where(item), spans);
    if (m.has("fault_onset_s")) r.onset_s = m.number("fault_onset_s", 0.0, 1e9);
    r.fault = m.text("fault", r.onset_s ? "unlabelled" : "none");
    require_printable(r.fault, spec.where(item), "the fault label");
    // As the manifest refuses it: a labelled fault without its onset would count as healthy.
    if (!r.onset_s && r.fault != "none")
      throw InputError(spec.where(item) + ": a fault without an onset (fault_onset_s)");
    runs.push_back(r);
  } else if (m.has("synthetic")) {
    io::YamlMap g = m.map("synthetic");
    SyntheticRunSpec s;
    s.fidelity = fidelity_of(g.text("fidelity", s.fidelity), dir);
    try {
      load_fidelity(s.fidelity);  // an unknown preset or a bad file refused now, not in a job
    } catch (const InputError& e) {
      throw InputError(spec.where(item) + ": synthetic fidelity: " + e.what());
    }
    std::string fault = g.text("fault", "none");
    require_printable(fault, spec.where(item), "the synthetic fault");
    if (fault != "none") {
      try {
        parse_faults(fault);
      } catch (const FieldError& e) {
        throw InputError(spec.where(item) + ": synthetic fault: " + e.problem());
      }
      s.faults = {fault};
    }
    s.x_m = g.number("x_m", -100.0, 100.0, s.x_m);
    s.y_m = g.number("y_m", -100.0, 100.0, s.y_m);
    s.heading_rad = g.number("heading_rad", -100.0, 100.0, s.heading_rad);
    s.duration_s = g.number("duration_s", 1.0, 3600.0, s.duration_s);
    s.dropout_rate = g.number("dropout_rate", 0.0, 0.5, s.dropout_rate);
    const long count = g.integer("count", 1, 10000, 1);
    // Starts spread over a disc about the arena's centre, drawn from the run's seed here, so
    // that the job holds the start it simulates from.
    const double disc_m = g.number("start_disc_radius_m", 0.0, 10.0, 0.0);
    g.finish();
    for (long k = 1; k <= count; ++k) {
      SweepRun r;
      r.synthetic = s;
      r.synthetic->run_seed = static_cast<std::uint64_t>(k);
      if (disc_m > 0.0) {
        Rng draw(static_cast<std::uint64_t>(k), kStartStream);
        const double radius = disc_m * std::sqrt(draw.uniform01());
        const double angle = 2.0 * M_PI * draw.uniform01();
        r.synthetic->x_m = radius * std::cos(angle);
        r.synthetic->y_m = radius * std::sin(angle);
        r.synthetic->heading_rad = 2.0 * M_PI * draw.uniform01() - M_PI;
      }
      r.onset_s = s.faults.empty() ? std::nullopt : onset_of(fault);
      r.fault = s.faults.empty() ? "none" : fault;
      runs.push_back(r);
    }
    check_synthetic_runs(runs, spec.where(item));
  } else {
    throw InputError(spec.where(item) + ": a run is a file, or a mapping with file, manifest or " +
                     "synthetic");
  }
  m.finish();
  return runs;
}

json nullable_json(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json synthetic_json(const SyntheticRunSpec& s) {
  return {{"fidelity", s.fidelity},
          {"faults", s.faults},
          {"start", {s.x_m, s.y_m, s.heading_rad}},
          {"duration_s", s.duration_s},
          {"dropout_rate", s.dropout_rate},
          {"run_seed", s.run_seed}};
}

/// Everything a job does, as JSON: what its id is the hash of.
json content_json(const SweepJob& j) {
  json run = {{"file", j.run.file},
              {"onset_s", nullable_json(j.run.onset_s)},
              {"fault", j.run.fault},
              {"synthetic", j.run.synthetic ? synthetic_json(*j.run.synthetic) : json(nullptr)}};
  json group = json::array();
  for (const auto& [axis, value] : j.group) group.push_back({axis, value});
  return {{"task", "detect"},
          {"fidelity", j.fidelity},
          {"calibration", j.calibration},
          {"period_s", j.period_s},
          {"samples", j.samples},
          {"smooth_windows", j.smooth_windows},
          {"score", j.score},
          {"false_alarm_rate_per_h", nullable_json(j.false_alarm_rate_per_h)},
          {"threshold", nullable_json(j.threshold)},
          {"seed", j.seed},
          {"run", run},
          {"group", group}};
}

std::string job_id(const SweepJob& j) { return hex16(fnv1a(content_json(j).dump())); }

/// The values of one axis as the job fields they set.
using Setter = std::function<void(SweepJob&)>;

/// The setter of one job field to `value`.
template <class Field, class Value>
Setter set_field(Field SweepJob::*field, Value value) {
  return [field, value](SweepJob& j) { j.*field = value; };
}

/// The setter of the axis (period_s, false_alarm_rate_per_h or threshold) whose values are
/// decimal numbers.
Setter number_axis(const std::string& axis, double value) {
  if (axis == "period_s") return set_field(&SweepJob::period_s, value);
  if (axis == "threshold") return set_field(&SweepJob::threshold, value);
  return set_field(&SweepJob::false_alarm_rate_per_h, value);
}
struct AxisValues {
  std::string axis;
  std::vector<std::string> texts;  ///< per value, its text for the group
  std::vector<Setter> set;
};

/// Throws InputError (at `where`) when two values of the axis set the job alike: values written
/// differently (5 and 5.0, a path and ./path) are one value listed twice.
void require_distinct_values(const AxisValues& a, const std::string& where) {
  std::map<std::string, std::size_t> seen;
  for (std::size_t k = 0; k < a.set.size(); ++k) {
    SweepJob alone;
    a.set[k](alone);
    const auto [at, fresh] = seen.emplace(content_json(alone).dump(), k);
    if (!fresh) {
      throw InputError(where + ": axis " + a.axis + ": '" + a.texts[k] + "' is '" +
                       a.texts[at->second] +
                       "' again (two jobs are the same): list each value once");
    }
  }
}

AxisValues axis_values(const std::string& axis, const YAML::Node& node, const io::YamlMap& spec,
                       const fs::path& dir, RunSpans& spans) {
  AxisValues a{axis, {}, {}};
  std::vector<YAML::Node> items;
  if (node.IsSequence()) {
    for (const YAML::Node& n : node) items.push_back(n);
  } else if (node.IsScalar()) {
    items.push_back(node);
  }
  if (items.empty()) throw InputError(spec.where(node) + ": axis " + axis + " is empty");
  for (const YAML::Node& n : items) {
    if (axis == "run") {
      for (const SweepRun& r : runs_of(n, spec, dir, spans)) {
        a.texts.push_back(r.file.empty() ? "synthetic" : r.file);
        a.set.push_back([r](SweepJob& j) { j.run = r; });
      }
      continue;
    }
    const std::string text = scalar_text(n, spec, axis);
    a.texts.push_back(text);
    if (axis == "fidelity") {
      const std::string f = fidelity_of(text, dir);
      try {
        load_fidelity(f);
      } catch (const InputError& e) {
        throw InputError(spec.where(n) + ": axis fidelity: " + e.what());
      }
      a.set.push_back([f](SweepJob& j) { j.fidelity = f; });
    } else if (axis == "calibration") {
      const std::string c = text == "shipped" ? "" : spec_path_of(text, dir);
      if (!c.empty()) load_calibration(c);  // its own file:line message when it is bad
      a.set.push_back([c](SweepJob& j) { j.calibration = c; });
    } else if (axis == "period_s" || axis == "false_alarm_rate_per_h" || axis == "threshold") {
      a.set.push_back(number_axis(axis, number_of(n, spec, axis)));
    } else if (axis == "samples") {
      a.set.push_back(set_field(&SweepJob::samples, int(integer_of(n, spec, axis, 3, 1000000))));
    } else if (axis == "smooth_windows") {
      a.set.push_back(
          set_field(&SweepJob::smooth_windows, int(integer_of(n, spec, axis, 1, 1000))));
    } else if (axis == "score") {
      try {
        parse_detection_score(text);
      } catch (const FieldError& e) {
        throw InputError(spec.where(n) + ": axis score: " + e.problem());
      }
      a.set.push_back([text](SweepJob& j) { j.score = text; });
    } else {  // seed
      a.set.push_back(
          set_field(&SweepJob::seed, std::uint64_t(integer_of(n, spec, axis, 0, 1L << 53))));
    }
  }
  require_distinct_values(a, spec.where(node));
  return a;
}

/// Throws InputError (at `where`) unless the detector accepts the job's settings with the job's
/// calibration (its tracking noise sets the detector's), as the job gives them to it.
/// `calibrations` keeps those loaded, by path.
void check_settings(const SweepJob& j, const std::string& where,
                    std::map<std::string, Calibration>& calibrations) {
  auto it = calibrations.find(j.calibration);
  if (it == calibrations.end()) {
    it = calibrations
             .emplace(j.calibration,
                      load_calibration(or_shipped(j.calibration, default_calibration_yaml)))
             .first;
  }
  try {
    detector_settings(detector_choices(j), it->second.spread);
  } catch (const FieldError& e) {
    throw InputError(where + ": " + e.what());
  }
}

/// Throws InputError (at `where`) when the job's run is shorter than one period (a job finds no
/// window in it): a recorded run by the span of its frames, a synthetic one by its duration.
void check_length(const SweepJob& j, const RunSpans& spans, const std::string& where) {
  const double span_s = j.run.synthetic ? j.run.synthetic->duration_s : spans.at(j.run.file);
  // A window needs a frame at its start and at its end (up to rounding of the frame times).
  if (span_s + 1e-6 >= j.period_s) return;
  throw InputError(where + ": job " + std::to_string(j.index) + ": the run " +
                   (j.run.synthetic ? std::string("(synthetic)") : j.run.file) + " lasts " +
                   number_text(span_s) + " s, shorter than one " + number_text(j.period_s) +
                   " s period");
}

}  // namespace

DetectorChoices detector_choices(const SweepJob& job) {
  DetectorChoices c;
  c.period_s = job.period_s;
  c.samples = job.samples;
  c.smooth_windows = job.smooth_windows;
  c.score = parse_detection_score(job.score);
  c.threshold = job.threshold;
  c.false_alarm_rate_per_h = job.false_alarm_rate_per_h;
  c.seed = job.seed;
  return c;
}

SweepPlan plan_sweep(const std::string& spec_path) {
  note_input(spec_path);
  const YAML::Node root = io::load_yaml_file(spec_path);
  io::YamlMap spec(root, spec_path, "a sweep spec");
  const fs::path dir = fs::absolute(fs::path(spec_path)).parent_path();
  SweepPlan plan;
  plan.name = spec.text("sweep", fs::path(spec_path).stem().string());
  spec.choice("task", {"detect"}, "detect");
  std::vector<AxisValues> values;
  RunSpans spans;
  for (const std::string& axis : spec.keys_of("axes")) {
    const YAML::Node node = root["axes"][axis];
    if (std::find(kAxes.begin(), kAxes.end(), axis) == kAxes.end()) {
      std::string known;
      for (const std::string& k : kAxes) known += (known.empty() ? "" : ", ") + k;
      throw InputError(spec.where(node) + ": unknown axis '" + axis + "' (known: " + known + ")");
    }
    values.push_back(axis_values(axis, node, spec, dir, spans));
  }
  spec.finish();
  if (values.empty()) throw InputError(spec.where(root) + ": the spec has no axes");
  if (std::none_of(values.begin(), values.end(),
                   [](const AxisValues& a) { return a.axis == "run"; }))
    throw InputError(spec.where(root["axes"]) +
                     ": the spec has no run axis (the runs to detect on)");
  long count = 1;
  for (const AxisValues& a : values) {
    count *= static_cast<long>(a.set.size());
    if (count > kMaxSweepJobs) {
      throw InputError(spec.where(root["axes"]) + ": the axes make more than " +
                       std::to_string(kMaxSweepJobs) + " jobs (the most a sweep may hold)");
    }
  }
  plan.jobs.reserve(static_cast<std::size_t>(count));
  std::map<std::string, Calibration> calibrations;
  std::vector<std::size_t> at(values.size(), 0);  // odometer, the last axis fastest
  for (long k = 0; k < count; ++k) {
    SweepJob j;
    j.index = static_cast<int>(k);
    for (std::size_t a = 0; a < values.size(); ++a) {
      values[a].set[at[a]](j);
      if (values[a].axis != "seed" && values[a].axis != "run")
        j.group.emplace_back(values[a].axis, values[a].texts[at[a]]);
    }
    check_settings(j, spec.where(root["axes"]), calibrations);
    check_length(j, spans, spec.where(root["axes"]));
    j.id = job_id(j);
    plan.jobs.push_back(std::move(j));
    for (std::size_t a = values.size(); a-- > 0;) {
      if (++at[a] < values[a].set.size()) break;
      at[a] = 0;
    }
  }
  std::set<std::string> ids;
  std::uint64_t h = fnv1a(plan.name);
  for (const SweepJob& j : plan.jobs) {
    if (!ids.insert(j.id).second) {
      throw InputError(spec.where(root["axes"]) + ": two jobs are the same (job " +
                       std::to_string(j.index) + "): an axis lists a value twice");
    }
    h = fnv1a(j.id, h);
  }
  plan.spec_hash = hex16(h);
  for (SweepJob& j : plan.jobs) j.spec_hash = plan.spec_hash;
  return plan;
}

std::string jobs_jsonl(const SweepPlan& plan) {
  std::string out;
  for (const SweepJob& j : plan.jobs) {
    json line = {{"index", j.index},
                 {"id", j.id},
                 {"spec_hash", j.spec_hash},
                 {"sweep", plan.name},
                 {"job", content_json(j)}};
    out += line.dump() + "\n";
  }
  return out;
}

std::vector<SweepJob> read_jobs(const std::string& path,
                                const std::function<std::vector<int>(std::size_t)>& choose) {
  note_input(path);
  io::TextInput in(path);
  // Every line is kept, so that a process running a few jobs of a large sweep parses only those.
  std::vector<std::pair<long, std::string>> lines;  // (line number, text) of each job
  std::string text;
  while (in.read_line(text)) {
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (!text.empty()) lines.emplace_back(in.line(), std::move(text));
  }
  if (lines.empty()) throw InputError::in_file(in.name(), "holds no jobs");
  std::vector<SweepJob> jobs;
  for (const int k : choose(lines.size())) {
    const auto& [line, job_text] = lines.at(static_cast<std::size_t>(k));
    const auto bad = [&, line = line](const std::string& what) {
      return InputError::at_line(in.name(), line, what);
    };
    SweepJob j;
    try {
      const json l = json::parse(job_text);
      const json& c = l.at("job");
      j.index = l.at("index").get<int>();
      j.id = l.at("id").get<std::string>();
      j.spec_hash = l.at("spec_hash").get<std::string>();
      if (c.at("task").get<std::string>() != "detect") throw bad("unknown task");
      j.fidelity = c.at("fidelity").get<std::string>();
      j.calibration = c.at("calibration").get<std::string>();
      j.period_s = c.at("period_s").get<double>();
      j.samples = c.at("samples").get<int>();
      j.smooth_windows = c.at("smooth_windows").get<int>();
      j.score = c.at("score").get<std::string>();
      if (!c.at("false_alarm_rate_per_h").is_null())
        j.false_alarm_rate_per_h = c.at("false_alarm_rate_per_h").get<double>();
      if (!c.at("threshold").is_null()) j.threshold = c.at("threshold").get<double>();
      j.seed = c.at("seed").get<std::uint64_t>();
      const json& r = c.at("run");
      j.run.file = r.at("file").get<std::string>();
      if (!r.at("onset_s").is_null()) j.run.onset_s = r.at("onset_s").get<double>();
      j.run.fault = r.at("fault").get<std::string>();
      if (!r.at("synthetic").is_null()) {
        const json& s = r.at("synthetic");
        SyntheticRunSpec g;
        g.fidelity = s.at("fidelity").get<std::string>();
        g.faults = s.at("faults").get<std::vector<std::string>>();
        g.x_m = s.at("start").at(0).get<double>();
        g.y_m = s.at("start").at(1).get<double>();
        g.heading_rad = s.at("start").at(2).get<double>();
        g.duration_s = s.at("duration_s").get<double>();
        g.dropout_rate = s.at("dropout_rate").get<double>();
        g.run_seed = s.at("run_seed").get<std::uint64_t>();
        j.run.synthetic = g;
      }
      for (const json& g : c.at("group"))
        j.group.emplace_back(g.at(0).get<std::string>(), g.at(1).get<std::string>());
    } catch (const json::exception& e) {
      throw bad(std::string("not a sweep job (") + e.what() + ")");
    }
    if (job_id(j) != j.id) throw bad("the job's id does not match what it holds (edited?)");
    if (j.index != k)
      throw bad("job index " + std::to_string(j.index) + ", expected " + std::to_string(k));
    if (!jobs.empty() && j.spec_hash != jobs.front().spec_hash) {
      throw bad("a job of another spec (spec hash " + j.spec_hash + ", job " +
                std::to_string(jobs.front().index) + "'s " + jobs.front().spec_hash + ")");
    }
    jobs.push_back(std::move(j));
  }
  return jobs;
}

std::vector<SweepJob> read_jobs(const std::string& path) {
  return read_jobs(path, [](std::size_t count) {
    std::vector<int> every(count);
    for (std::size_t k = 0; k < count; ++k) every[k] = static_cast<int>(k);
    return every;
  });
}

}  // namespace foresight
