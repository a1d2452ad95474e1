#include <algorithm>
#include <iostream>
#include <sstream>
#include <utility>
#include <vector>

#include "cli/verbs.hpp"
#include "foresight/core/error.hpp"
#include "io/csv_reader.hpp"

namespace foresight::cli {

void add_json_option(CLI::App& cmd, CommonOptions& o) {
  cmd.add_flag("--json", o.json, "print one JSON object on stdout");
}

void add_common_options(CLI::App& cmd, CommonOptions& o) {
  cmd.add_option("--robot", o.robot_urdf, "robot URDF (default: the shipped e-puck)");
  cmd.add_option("--arena", o.arena_urdf, "arena URDF (default: the shipped 800 mm arena)");
  cmd.add_option("--fidelity", o.fidelity, "preset (minimal, raycast, dynamic) or FILE.yaml")
      ->capture_default_str();
  cmd.add_option("--calibration", o.calibration_yaml,
                 "calibration YAML (default: the shipped one)");
  cmd.add_option("--seed", o.seed, "random seed; the same seed gives the same result")
      ->capture_default_str();
  cmd.add_option("--threads", o.threads,
                 "worker threads (0: all cores); results do not depend on it")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  add_json_option(cmd, o);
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

Scene load_scene(const CommonOptions& o) {
  return foresight::load_scene(
      SceneFiles{o.robot_urdf, o.arena_urdf, o.calibration_yaml, o.fidelity});
}

nlohmann::json settings_json(const CommonOptions& o, const Scene& scene) {
  const Fidelity& f = scene.fidelity;
  return {
      {"robot", scene.robot.source},
      {"arena", scene.arena.source},
      {"calibration", scene.calibration.source},
      {"fidelity_settings",
       {{"name", f.name},
        {"dynamics", to_string(f.dynamics)},
        {"sensor", to_string(f.sensor)},
        {"rays_per_sensor", f.rays_per_sensor},
        {"dt_s", f.dt_s},
        {"substeps", f.substeps},
        {"sensor_refresh_hz", f.sensor_refresh_hz},
        {"reading_noise", f.reading_noise},
        {"wheel_noise", f.wheel_noise}}},
      {"fault", {{"left_scale", scene.fault.left_scale}, {"right_scale", scene.fault.right_scale}}},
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

const FlagNames kDetectorFlagNames = {
    {"period_s", "--period"},   {"samples", "--samples"},   {"smooth_windows", "--smooth"},
    {"score", "--score"},       {"threshold", "--threshold"}, {"max_gap_s", "--max-gap"},
    {"position_noise_m", "--position-noise"}, {"start_s", "--start"}, {"threads", "--threads"},
    {"body", "--body"}};

void with_flag_names(const FlagNames& names, const std::function<void()>& body) {
  try {
    body();
  } catch (const FieldError& e) {
    for (const FlagName& n : names)
      if (e.field() == n.field) throw InputError(std::string(n.flag) + ": " + e.problem());
    throw;
  }
}

void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << "\n"; }

}  // namespace foresight::cli
