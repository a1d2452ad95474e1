#pragma once
// The verbs of the `foresight` command. Each verb lives in its own verb_NAME.cpp and adds its
// subcommand to the app; its callback does the work, prints JSON on stdout with --json, and
// throws foresight::InputError for bad input (main turns that into one line and exit 2).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "foresight/pose.hpp"
#include "foresight/scene.hpp"

namespace foresight::cli {

/// Flags every model-using verb shares (see ../shared/spec/cli.md).
struct CommonOptions {
  std::string robot_urdf;        ///< default: the shipped e-puck
  std::string arena_urdf;        ///< default: the shipped 800 mm arena
  std::string fidelity = "minimal";
  std::string calibration_yaml;  ///< default: the shipped calibration
  unsigned long long seed = 1;
  int threads = 0;  ///< 0: all cores
  bool json = false;
};

/// Adds --robot, --arena, --fidelity, --calibration, --seed, --threads, --json to `cmd`.
void add_common_options(CLI::App& cmd, CommonOptions& options);
/// Adds only --json (for verbs that do not build a model, such as `track`).
void add_json_option(CLI::App& cmd, CommonOptions& options);

/// Parses a command-line pose `X,Y,DEG` (metres, metres, degrees) into SI units.
/// Throws InputError naming `flag` when it is not three finite numbers.
Pose2 parse_pose(const std::string& text, const std::string& flag);

/// Loads the scene the common options name.
Scene load_scene(const CommonOptions& options);

/// The effective settings of a run, recorded next to every result: files, fidelity, seed.
nlohmann::json settings_json(const CommonOptions& options, const Scene& scene);

/// Records the command line (main calls it first) and returns it, for files that say how they
/// were produced.
void set_command_line(int argc, char** argv);
const std::string& command_line();

/// Prints `j` on stdout (with --json: one object, nothing else).
void print_json(const nlohmann::json& j);

void add_simulate_verb(CLI::App& app);
void add_predict_verb(CLI::App& app);
void add_calibrate_verb(CLI::App& app);
void add_track_verb(CLI::App& app);

}  // namespace foresight::cli
