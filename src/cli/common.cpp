#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "cli/verbs.hpp"
#include "detect/run_manifest.hpp"
#include "foresight/core/error.hpp"
#include "foresight/predict/predictor.hpp"
#include "foresight/track/tracked_pose.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_reader.hpp"

namespace foresight::cli {

CLI::Validator decimal_integer(std::int64_t lo, std::uint64_t hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        std::int64_t v = 0;
        if (!parse_decimal_integer(text, lo, hi, v))
          return "expected a decimal integer in " + range + ", got '" + text + "'";
        // Without leading zeros, so that CLI11's conversion (base 0) cannot read "010" as 8.
        const std::size_t digits = text.find_first_not_of("-0");
        text = (text[0] == '-' ? "-" : "") +
               (digits == std::string::npos ? std::string("0") : text.substr(digits));
        if (text == "-0") text = "0";
        return "";
      },
      "in " + range);
}

void add_json_option(CLI::App& cmd, bool& json) {
  cmd.add_flag("--json", json, "print one JSON object on stdout");
}

void add_common_options(CLI::App& cmd, CommonOptions& o) {
  cmd.add_option("--robot", o.robot_urdf, "robot URDF (default: the shipped e-puck)");
  cmd.add_option("--arena", o.arena_urdf, "arena URDF (default: the shipped 800 mm arena)");
  cmd.add_option("--fidelity", o.fidelity, "preset (minimal, raycast, dynamic) or FILE.yaml")
      ->capture_default_str();
  cmd.add_option("--calibration", o.calibration_yaml,
                 "calibration YAML (default: the shipped one)");
  cmd.add_option("--controller", o.controller,
                 "the robot's controller: braitenberg (the spec's) or wall_follower")
      ->capture_default_str();
  add_seed_option(cmd, o.seed, "random seed; the same seed gives the same result");
  add_threads_option(cmd, o.threads, "worker threads (0: all cores); results do not depend on it");
  add_json_option(cmd, o.json);
}

void add_seed_option(CLI::App& cmd, unsigned long long& seed, const std::string& help) {
  add_ranged_option(cmd, "--seed", seed, help, 0, std::numeric_limits<std::uint64_t>::max());
}

void add_threads_option(CLI::App& cmd, int& threads, const std::string& help) {
  add_ranged_option(cmd, "--threads", threads, help, 0, 1024);
}

CLI::Option* add_int_option(CLI::App& cmd, const std::string& name, int& value,
                            const std::string& help) {
  return cmd.add_option(name, value, help)
      ->transform(decimal_integer(std::numeric_limits<int>::min(), std::numeric_limits<int>::max())
                      .description(""))  // the library says which range
      ->capture_default_str();
}

void add_start_flags(CLI::App& cmd, std::vector<std::string>& poses, const std::string& pose_help,
                     std::vector<std::string>& faults, const std::string& fault_help) {
  cmd.add_option("--pose", poses,
                 pose_help +
                     " X,Y,DEG (m, m, deg); repeat it for a swarm: each --pose is one robot "
                     "(epuck1, epuck2, ... in order), simulated together")
      ->required()
      ->expected(1)
      ->take_all();
  cmd.add_option("--fault", faults,
                 fault_help +
                     " (repeatable): left|right=SCALE, left|right=stuck, bias=left|right:STEPS, "
                     "irI=dead|stuck|noisy:SD, each with an optional @ONSET (s); in a swarm "
                     "epuckK: before it hits robot K only")
      ->expected(1)
      ->take_all();
}

void add_output_flags(CLI::App& cmd, std::string& out, const std::string& out_help,
                      std::string* figures, const std::string& figures_help) {
  cmd.add_option("--out", out, out_help);
  if (figures != nullptr)
    cmd.add_option("--figures", *figures,
                   "draw " + figures_help + " (PNG and SVG) into this directory");
}

Pose2 parse_pose(const std::string& text, const std::string& flag) {
  std::vector<std::string> parts;
  io::split_csv_line(text, parts);
  double v[3];
  if (parts.size() != 3 || !io::parse_finite(parts[0], v[0]) || !io::parse_finite(parts[1], v[1]) ||
      !io::parse_finite(parts[2], v[2]))
    throw InputError(flag + ": expected X,Y,DEG (metres, metres, degrees), got '" + text + "'");
  return {v[0], v[1], wrap_angle(v[2] * M_PI / 180.0)};
}

std::vector<Pose2> parse_poses(const std::vector<std::string>& texts, const std::string& flag) {
  std::vector<Pose2> poses;
  for (const std::string& text : texts) poses.push_back(parse_pose(text, flag));
  return poses;
}

StartSigma start_sigma(const std::string& text, const Calibration& calibration) {
  if (text.empty()) {
    return {calibration.spread.placed_start_position_sd_m,
            calibration.spread.placed_start_heading_sd_rad};
  }
  std::vector<std::string> parts;
  io::split_csv_line(text, parts);
  double v[2];
  if (parts.size() != 2 || !io::parse_finite(parts[0], v[0]) || !io::parse_finite(parts[1], v[1]) ||
      !(v[0] >= 0.0 && v[0] <= kMaxStartPositionSdM) ||
      !(v[1] >= 0.0 && v[1] <= kMaxStartHeadingSdDeg)) {
    throw InputError(
        "--start-sigma: expected X_M,HEADING_DEG, two numbers >= 0 (at most 0.1 m "
        "and 180 deg), got '" +
        text + "'");
  }
  return {v[0], v[1] * M_PI / 180.0};
}

void add_start_sigma_flag(CLI::App& cmd, std::string& text) {
  cmd.add_option("--start-sigma", text,
                 "uncertainty of the start X_M,HEADING_DEG: each rollout draws its own start "
                 "(default: the calibration's spread of a hand-placed start)");
}

Scene load_scene(const CommonOptions& o) {
  return foresight::load_scene(
      SceneFiles{o.robot_urdf, o.arena_urdf, o.calibration_yaml, o.fidelity, o.controller});
}

std::vector<std::string>& deferred_warnings() {
  static std::vector<std::string> warnings;
  return warnings;
}

void defer_warning(const std::string& message) { deferred_warnings().push_back(message); }

void print_deferred_warnings() {
  std::cout.flush();  // after what the verb printed
  std::fflush(stdout);
  for (const std::string& w : deferred_warnings())
    std::fprintf(stderr, "foresight: warning: %s\n", w.c_str());
}

void warn_without_process_noise(const Scene& scene) {
  const std::string& preset = scene.fidelity.preset;
  if (scene.calibration.spread.process.count(preset) != 0) return;
  defer_warning(scene.calibration.source + " holds no process noise for the " + preset +
                " preset: the predicted spread is that of the wheel and reading noise alone, "
                "narrower than the recorded robot's (fit one with `foresight calibrate spread "
                "--fidelity " +
                preset + "`)");
}

void add_spread_data_flags(CLI::App& cmd, SpreadDataOptions& o, const std::string& what) {
  cmd.add_option("--runs", o.runs,
                 "manifest CSV of runs (file,fault_onset_s): their healthy windows are " + what);
  cmd.add_option("--repeats", o.repeats,
                 "healthy runs from one hand-placed start: their windows are " + what + " too");
  add_list_option(cmd, "--periods", o.periods_s, "window lengths (s)");
  add_int_option(cmd, "--samples", o.samples, "rollouts per window");
  cmd.add_option("--body", o.body, "rigid body of the robot in Motive exports")
      ->capture_default_str();
  cmd.add_option("--up", o.up, "Motive's up axis: y or z")->capture_default_str();
  cmd.add_option("--max-gap", o.max_gap_s, "longest tracking gap bridged (s)")
      ->capture_default_str();
}

std::vector<LabelledTrack> load_spread_runs(const SpreadDataOptions& o,
                                            const TrackingCalibration& pivot) {
  if (o.runs.empty() && o.repeats.empty())
    throw InputError("--runs or --repeats: give the recorded runs");
  require_max_gap(o.max_gap_s);  // before any gap is bridged (as detect checks it)
  return load_labelled_runs(o.runs, o.repeats, o.body, parse_up_axis(o.up), pivot);
}

SpreadSettings spread_settings(const SpreadDataOptions& o, const CommonOptions& common,
                               const SpreadCalibration& spread) {
  return foresight::spread_settings(spread, o.samples, common.seed, common.threads);
}

nlohmann::json settings_json(const CommonOptions& o, const Scene& scene) {
  nlohmann::json fidelity = nlohmann::json::object();
  visit_axes(scene.fidelity,
             [&fidelity](const char* key, const auto& value) { fidelity[key] = value; });
  return {{"robot", scene.robot.source},
          {"arena", scene.arena.source},
          {"calibration", scene.calibration.source},
          {"fidelity_settings", fidelity},
          {"controller", scene.controller->name()},
          {"fault", faults_json(scene.faults)},
          {"seed", o.seed}};
}

namespace {
std::string& recorded_command_line() {
  static std::string line;
  return line;
}
}  // namespace

void set_command_line(int argc, char** argv) {
  std::string s = "foresight";
  for (int i = 1; i < argc; ++i) s += std::string(" ") + argv[i];
  recorded_command_line() = s;
}

const std::string& command_line() { return recorded_command_line(); }

namespace {
std::vector<std::pair<int, AddVerb>>& verb_registry() {
  static std::vector<std::pair<int, AddVerb>> verbs;
  return verbs;
}
}  // namespace

bool register_verb(int order, AddVerb add) {
  verb_registry().emplace_back(order, add);
  return true;
}

void add_registered_verbs(CLI::App& app) {
  auto verbs = verb_registry();
  std::stable_sort(verbs.begin(), verbs.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& v : verbs) v.second(app);
}

namespace {

struct FlagName {
  const char* field;
  const char* flag;
};

/// The library's fields and the flags that set them, in every verb that has them.
const FlagName kFlagNames[] = {
    {"controller", "--controller"},
    {"quiet_s", "--quiet"},
    {"lost_after_s", "--lost-after"},
    {"start", "--pose"},
    {"others", "--pose"},
    {"horizon_s", "--horizon"},
    {"samples", "--samples"},
    {"threads", "--threads"},
    {"fault", "--fault"},
    {"t0_s", "--t0"},
    {"duration_s", "--duration"},
    {"take_name", "--tracking-out"},
    {"tracking_rate_hz", "--tracking-rate"},
    {"dropout_rate", "--dropout"},
    {"step_s", "--step"},
    {"period_s", "--period"},
    {"smooth_windows", "--smooth"},
    {"score", "--score"},
    {"threshold", "--threshold"},
    {"max_gap_s", "--max-gap"},
    {"position_noise_m", "--position-noise"},
    {"false_alarm_rate_per_h", "--false-alarm-rate"},
    {"start_position_sd_m", "--start-sigma"},
    {"start_heading_sd_rad", "--start-sigma"},
    {"start_s", "--start"},
    {"body", "--body"},
    {"bodies", "--body"},
    {"healthy", "--healthy"},
    {"faulty", "--faulty"},
    {"horizons_s", "--horizons"},
    {"speed_samples", "--speed-samples"},
    {"speed_horizon_s", "--speed-horizon"},
    {"speed_threads", "--threads-list"},
    {"min_timing_s", "--min-timing"},
    {"accuracy_samples", "--samples"},
    {"detection_samples", "--detection-samples"},
    {"endpoint_times_s", "--times"},
    {"detection_periods_s", "--periods"},
    {"level_budget_s", "--level-budget"},
    {"seeds", "--seeds"},
    {"preset_budget_s", "--preset-budget"},
    {"accuracy_threads", "--threads"},
    {"levels", "--levels"},
    {"periods_s", "--periods"},
    {"wheel_gain_time_s", "--gain-time"},
    {"tail_dof", "--tail-dof"},
    {"model", "--model"},
    {"rays_per_sensor", "--rays"},
    {"tracking", "--tracking"},
    {"onboard", "--onboard"},
    {"runs", "--runs"},
    {"serve_address", "--serve"},
};

/// Where a verb's flag for a field is not the one above.
struct VerbFlagName {
  const char* verb;
  FlagName name;
};
const VerbFlagName kVerbFlagNames[] = {
    {"simulate", {"horizon_s", "--duration"}},
    {"evaluate motion", {"horizon_s", "--horizons"}},
};

}  // namespace

std::string flag_message(const FieldError& error, const std::string& verb) {
  for (const VerbFlagName& v : kVerbFlagNames)
    if (verb == v.verb && error.field() == v.name.field)
      return std::string(v.name.flag) + ": " + error.problem();
  for (const FlagName& n : kFlagNames)
    if (error.field() == n.field) return std::string(n.flag) + ": " + error.problem();
  return error.what();
}

void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << "\n"; }

void note_flag_inputs(const CLI::App& cmd) {
  std::vector<OutputPath> outputs;
  for (const CLI::Option* option : cmd.get_options()) {
    const std::string name = option->get_name();
    const bool output = name == "--out" || name == "--figures" || name == "--tracking-out" ||
                        name == "--onboard-out";
    for (const std::string& value : option->results()) {
      if (output)
        outputs.push_back({value, name});
      else
        note_input(value, name);
    }
  }
  require_distinct_outputs(outputs);
}

}  // namespace foresight::cli
