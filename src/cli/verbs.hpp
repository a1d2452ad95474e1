#pragma once
// The verbs of the `foresight` command. Each verb lives in its own verb_NAME.cpp and adds its
// subcommand to the app; its callback does the work, prints JSON on stdout with --json, and
// throws foresight::InputError for bad input (main turns that into one line and exit 2).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <functional>
#include <string>
#include <vector>

#include "foresight/core/pose.hpp"
#include "foresight/model/scene.hpp"

namespace foresight::cli {

/// Flags every model-using verb shares (see ../shared/spec/cli.md).
struct CommonOptions {
  std::string robot_urdf;  ///< default: the shipped e-puck
  std::string arena_urdf;  ///< default: the shipped 800 mm arena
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

/// Which flag sets which field of the library's settings, so that a FieldError about the field
/// names the flag the user typed.
struct FlagName {
  const char* field;
  const char* flag;
};
using FlagNames = std::vector<FlagName>;

/// The fields the detector's flags set (detect, roc): period_s, samples, smooth_windows, score,
/// threshold, max_gap_s, position_noise_m, start_s, threads, body.
extern const FlagNames kDetectorFlagNames;

/// Runs `body`; a FieldError about a field of `names` becomes InputError `FLAG: problem`.
void with_flag_names(const FlagNames& names, const std::function<void()>& body);

/// Prints `j` on stdout (with --json: one object, nothing else).
void print_json(const nlohmann::json& j);

/// Adds one verb's subcommand to the app.
using AddVerb = void (*)(CLI::App& app);

/// Registers a verb; each verb_NAME.cpp calls it from a namespace-scope initialiser:
///   const bool registered = register_verb(40, add_my_verb);
/// `order` fixes the order of the verbs in --help. Returns true.
bool register_verb(int order, AddVerb add);

/// Adds every registered verb to `app`, in order.
void add_registered_verbs(CLI::App& app);

}  // namespace foresight::cli
