#pragma once
// What the fault-detection verbs (detect, repeats, roc, figures) share: their detector flags,
// and drawing figures with scripts/plot_figures.py.
#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "foresight/detect/detector.hpp"
#include "foresight/track/motive_csv.hpp"
#include "foresight/track/tracked_pose.hpp"
#include "io/atomic_file.hpp"
#include "study/result_json.hpp"

namespace foresight::cli {

/// The detector's flags as typed on the command line: the choices of the library's
/// DetectorChoices (its defaults; its score from `score`, its seed and threads from the common
/// flags), and how the tracking is read.
struct DetectorFlags {
  std::string body = "epuck";  ///< rigid body of a Motive export (ignored for a pose CSV)
  std::string up = "y";
  std::string score = to_string(DetectorChoices{}.score);
  DetectorChoices choices;
};

/// Adds --body, --up, --max-gap, --position-noise and --samples to `cmd`. With `bodies`,
/// --body is repeatable and fills it (its default: flags.body).
void add_tracking_flags(CLI::App& cmd, DetectorFlags& flags,
                        std::vector<std::string>* bodies = nullptr);
/// The swarm flags of detect (and detect --follow) as typed.
struct SwarmFlags {
  bool swarm = false;
  std::string neighbours;  ///< empty: not given (kDefaultNeighbourModel)
};

/// Adds --swarm and --neighbours to `cmd`.
void add_swarm_flags(CLI::App& cmd, SwarmFlags& flags);

/// The neighbour model of `flags`; throws InputError (naming --neighbours) for a bad value or
/// --neighbours without --swarm.
NeighbourModel neighbour_model(const SwarmFlags& flags);

/// Throws InputError (naming --body) unless the swarm's bodies are named once each, or are
/// {"all"} alone.
void require_swarm_bodies(const std::vector<std::string>& bodies);

/// Adds --smooth, --score, --threshold and --false-alarm-rate to `cmd` (each verb adds its own
/// --period).
void add_window_flags(CLI::App& cmd, DetectorFlags& flags);

/// The detector settings of `flags` with the seed and threads of the common options, and the
/// tracking's noise from `calibration` (its spread section) unless a flag says otherwise.
/// Throws InputError for a bad value, or a false-alarm rate with a fixed-threshold score.
DetectorSettings detector_settings(const DetectorFlags& flags, std::uint64_t seed, int threads,
                                   const Calibration& calibration);

/// The settings of one detection run of `flags` (detect, detect --swarm, --follow): those of
/// detector_settings with the run's first window at `start_s` (unset: its first frame) and
/// `keep_endpoints`, validated, with warn_about_threshold's warning for `fidelity`.
DetectorSettings run_detector_settings(const DetectorFlags& flags, std::uint64_t seed, int threads,
                                       const Scene& scene, const std::optional<double>& start_s,
                                       bool keep_endpoints);

/// Warns on stderr when a fixed default threshold (distance, smoothed, mahalanobis) is applied
/// outside what it was measured for (the minimal fidelity at a 10 s period).
void warn_about_threshold(const DetectorFlags& flags, const DetectorSettings& settings,
                          const Fidelity& fidelity);

/// Reads one tracked run with the flags' body and up axis (see load_robot_track).
RobotTrack load_track(const std::string& path, const DetectorFlags& flags,
                      const TrackingCalibration& pivot);

/// Writes what a detection verb was asked to write: with `figures_dir`, the figures of `kind`
/// drawn from `figure_data()` (their paths recorded in `j` under "figures"); with `out_csv`,
/// `csv()`. Returns the figures written.
std::vector<std::string> write_outputs(const std::string& kind, const std::string& figures_dir,
                                       const std::function<nlohmann::json()>& figure_data,
                                       const std::string& out_csv,
                                       const std::function<std::string()>& csv, nlohmann::json& j);

/// With --json, prints `j` alone; else runs `print_text` and names the `written` files.
void print_outcome(bool json, const nlohmann::json& j, const std::function<void()>& print_text,
                   const std::vector<std::string>& written);

/// Throws InputError unless figures can be drawn into `dir`: the directory exists and is
/// writable, and python3 with matplotlib runs. Called before long work starts.
void require_figures_possible(const std::string& dir);

/// Draws the figures of `kind` (detect, repeats, roc) from `data` into `dir` as PNG and SVG,
/// with the data itself saved as DIR/KIND_data.json, its `figure_kind` set to `kind` (so
/// `foresight figures` can redraw it).
/// Everything is drawn into a directory staged in `outputs`, which puts it in place with the
/// run's other outputs; throws InputError when the script fails. Returns the files `dir` will
/// hold once committed.
std::vector<std::string> write_figures(const std::string& kind, const nlohmann::json& data,
                                       const std::string& dir, StagedOutputs& outputs);

/// The text table of detection windows (detect, detect --follow), one writer for both: its
/// header line and one window's row (a skipped window says why), each without a line end; with
/// `body` non-null its first column is the body's name, 12 wide.
std::string window_text_header(const std::string* body_column);
std::string window_text_row(const DetectionWindow& w, const std::string* body);

}  // namespace foresight::cli
