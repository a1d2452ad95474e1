#pragma once
// The verbs of the `foresight` command. Each verb lives in its own verb_NAME.cpp and adds its
// subcommand to the app; its callback does the work, prints JSON on stdout with --json, and
// throws foresight::InputError for bad input (main turns that into one line and exit 2).
#include <CLI/CLI.hpp>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "foresight/calibrate/spread_fit.hpp"
#include "foresight/core/error.hpp"
#include "foresight/core/pose.hpp"
#include "foresight/model/scene.hpp"
#include "foresight/predict/forecast_score.hpp"
#include "foresight/track/tracked_pose.hpp"
#include "io/decimal_integer.hpp"
#include "study/result_json.hpp"

namespace foresight::cli {

/// Flags every model-using verb shares (see ../shared/spec/cli.md).
struct CommonOptions {
  std::string robot_urdf;  ///< default: the shipped e-puck
  std::string arena_urdf;  ///< default: the shipped 800 mm arena
  std::string fidelity = "minimal";
  std::string calibration_yaml;  ///< default: the shipped calibration
  std::string controller = "braitenberg";
  unsigned long long seed = 1;
  int threads = 0;  ///< 0: all cores
  bool json = false;
};

using io::parse_decimal_integer;  // the flags' integers (io/decimal_integer.hpp)

/// A CLI11 transform for an integer flag: parse_decimal_integer in [lo, hi], else the message
/// `expected a decimal integer in [lo, hi], got 'TEXT'` (CLI11 puts the flag before it); it
/// drops leading zeros before CLI11 converts the text.
/// CLI11's own conversion (strtoull/strtoll in base 0) reads "-1" as 2^64-1 and anything above
/// 2^64-1 as 2^64-1 for an unsigned flag, and "010" as 8, "0x10" as 16 for any.
CLI::Validator decimal_integer(std::int64_t lo, std::uint64_t hi);

/// Adds integer option `name` filling `value`: a decimal integer in [lo, hi] (decimal_integer),
/// its default shown in --help.
template <typename T>
CLI::Option* add_ranged_option(CLI::App& cmd, const std::string& name, T& value,
                               const std::string& help, std::int64_t lo, std::uint64_t hi) {
  return cmd.add_option(name, value, help)
      ->transform(decimal_integer(lo, hi))
      ->capture_default_str();
}

/// Adds --seed (a decimal integer in [0, 2^64-1]) filling `seed`.
void add_seed_option(CLI::App& cmd, unsigned long long& seed, const std::string& help);
/// Adds --threads (a decimal integer in [0, 1024]) filling `threads`.
void add_threads_option(CLI::App& cmd, int& threads, const std::string& help);
/// Adds integer option `name` (a decimal integer that fits an int; the library checks its
/// range and names the field) with its default shown in --help.
CLI::Option* add_int_option(CLI::App& cmd, const std::string& name, int& value,
                            const std::string& help);

/// Adds --robot, --arena, --fidelity, --calibration, --seed, --threads, --json to `cmd`.
void add_common_options(CLI::App& cmd, CommonOptions& options);
/// Adds only --json, setting `json` (for verbs that do not build a model, such as `track`).
void add_json_option(CLI::App& cmd, bool& json);

/// Adds the required, repeatable --pose X,Y,DEG (`pose_help` says which pose; each occurrence
/// one robot of a swarm, epuck1, epuck2, ... in order) and the repeatable --fault (`fault_help`;
/// each occurrence one text of foresight/control/fault.hpp's grammar).
void add_start_flags(CLI::App& cmd, std::vector<std::string>& poses, const std::string& pose_help,
                     std::vector<std::string>& faults, const std::string& fault_help);

/// Adds --out FILE (`out_help` says what it writes) and, with `figures`, --figures DIR
/// (`figures_help` says what is drawn).
void add_output_flags(CLI::App& cmd, std::string& out, const std::string& out_help,
                      std::string* figures = nullptr, const std::string& figures_help = "");

/// Adds a comma-separated list option NAME whose default is shown in --help.
template <class T>
CLI::Option* add_list_option(CLI::App& cmd, const std::string& name, std::vector<T>& values,
                             const std::string& help) {
  return cmd.add_option(name, values, help)->delimiter(',')->capture_default_str();
}

/// Parses a command-line pose `X,Y,DEG` (metres, metres, degrees) into SI units.
/// Throws InputError naming `flag` when it is not three finite numbers.
Pose2 parse_pose(const std::string& text, const std::string& flag);

/// Every --pose of a repeated flag (parse_pose each), in order: robot 0 first.
std::vector<Pose2> parse_poses(const std::vector<std::string>& texts, const std::string& flag);

/// A start's uncertainty (metres, radians).
struct StartSigma {
  double position_sd_m = 0.0;
  double heading_sd_rad = 0.0;
};

/// Parses `--start-sigma X_M,HEADING_DEG` (metres, degrees), or when `text` is empty the
/// calibration's placed-start spread. Throws InputError naming the flag for a value that is not
/// two finite numbers >= 0, or beyond 0.1 m or 180 deg.
StartSigma start_sigma(const std::string& text, const Calibration& calibration);

/// Adds --start-sigma to `cmd`.
void add_start_sigma_flag(CLI::App& cmd, std::string& text);

/// Loads the scene the common options name.
Scene load_scene(const CommonOptions& options);

/// A warning for stderr, printed by main once the verb has succeeded (a refused run prints
/// only its one-line reason).
void defer_warning(const std::string& message);
/// Prints the deferred warnings, each as `foresight: warning: MESSAGE`.
void print_deferred_warnings();

/// Warns (deferred) when the scene's calibration holds no process noise for its fidelity's
/// preset: its predictions then spread only by the wheel and reading noise, far less than the
/// recorded robot (calibrate spread fits one).
void warn_without_process_noise(const Scene& scene);

/// The effective settings of a run, recorded next to every result: files, fidelity, seed.
nlohmann::json settings_json(const CommonOptions& options, const Scene& scene);

/// The recorded runs `calibrate spread` and `evaluate spread` take, and how their windows are
/// cut and predicted.
struct SpreadDataOptions {
  std::string runs;                  ///< manifest CSV (file,fault_onset_s)
  std::vector<std::string> repeats;  ///< healthy runs from one hand-placed start
  std::vector<double> periods_s{5.0, 10.0};
  int samples = 100;
  std::string body = "epuck";
  std::string up = "y";
  double max_gap_s = 0.2;
};

/// Adds the flags of SpreadDataOptions to `cmd`; `what` says what the runs are for.
void add_spread_data_flags(CLI::App& cmd, SpreadDataOptions& o, const std::string& what);

/// The manifest's runs (with their onsets), then the repeats (healthy), read with `pivot`.
/// Throws InputError when neither is given.
std::vector<LabelledTrack> load_spread_runs(const SpreadDataOptions& o,
                                            const TrackingCalibration& pivot);

/// How the windows are predicted and scored: the options' samples, the common seed and threads,
/// and the tracking's noise from `spread` as the start's uncertainty and the observation noise.
SpreadSettings spread_settings(const SpreadDataOptions& o, const CommonOptions& common,
                               const SpreadCalibration& spread);

/// Records the command line (main calls it first) and returns it, for files that say how they
/// were produced.
void set_command_line(int argc, char** argv);
const std::string& command_line();

/// The message for a FieldError raised while running `verb` (its subcommand path, e.g.
/// "evaluate motion"): `FLAG: problem` with the flag that sets the field in that verb
/// (simulate's horizon_s is --duration; most fields have one flag in every verb), or the
/// library's own message when no flag sets it.
std::string flag_message(const FieldError& error, const std::string& verb);

/// Prints `j` on stdout (with --json: one object, nothing else).
void print_json(const nlohmann::json& j);

/// Records the files that `cmd`'s flags name, other than its outputs (--out, --figures), as
/// inputs of the run (note_input), and checks the outputs against them and each other
/// (require_distinct_outputs), so that an output onto an input or another output is refused
/// before any work.
void note_flag_inputs(const CLI::App& cmd);

/// A verb's subcommand and the options its flags fill in.
template <class Options>
struct Verb {
  CLI::App* cmd;
  Options* options;  ///< owned by the subcommand's callback
};

/// Adds subcommand `name` (`help` says what it does) to `parent`, with fresh Options that its
/// callback hands to `run` once the flags are parsed.
template <class Options, class Run>
Verb<Options> add_verb(CLI::App& parent, const std::string& name, const std::string& help,
                       Run run) {
  auto options = std::make_shared<Options>();
  CLI::App* cmd = parent.add_subcommand(name, help);
  cmd->callback([options, run, cmd] {
    note_flag_inputs(*cmd);
    run(*options);
  });
  return {cmd, options.get()};
}

/// add_verb for a verb that builds a model: with the common flags (add_common_options) filling
/// in `Options::common`.
template <class Options, class Run>
Verb<Options> add_model_verb(CLI::App& parent, const std::string& name, const std::string& help,
                             Run run) {
  const Verb<Options> verb = add_verb<Options>(parent, name, help, run);
  add_common_options(*verb.cmd, verb.options->common);
  return verb;
}

/// Adds one verb's subcommand to the app.
using AddVerb = void (*)(CLI::App& app);

/// Registers a verb; each verb_NAME.cpp calls it from a namespace-scope initialiser:
///   const bool registered = register_verb(40, add_my_verb);
/// `order` fixes the order of the verbs in --help. Returns true.
bool register_verb(int order, AddVerb add);

/// Adds every registered verb to `app`, in order.
void add_registered_verbs(CLI::App& app);

}  // namespace foresight::cli
