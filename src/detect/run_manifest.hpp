#pragma once
/// \file A manifest of recorded runs with known fault onsets: `file,fault_onset_s[,fault]`, one
/// run a line, the onset empty for a healthy run, the optional third column the fault's label.
#include <optional>
#include <string>
#include <vector>

#include "foresight/track/floor_track.hpp"
#include "foresight/track/tracked_pose.hpp"

namespace foresight {

/// One run of a manifest.
struct ManifestRun {
  std::string file;               ///< the tracking file (relative paths resolved)
  std::optional<double> onset_s;  ///< fault onset on the run clock; unset: a healthy run
  long line = 0;                  ///< line of the manifest that names it
  /// The fault's label (third column `fault`, e.g. left=0.85): "none" for a healthy run,
  /// "unlabelled" for a run with an onset in a two-column manifest.
  std::string fault = "none";
};

/// Reads a manifest CSV: header `file,fault_onset_s` or `file,fault_onset_s,fault`, then one run
/// a line, the onset empty for a healthy run. Relative file paths are taken from the manifest's
/// directory. Blank lines are skipped. Throws InputError `file:line: what` for an empty or binary
/// file, a wrong header, a row with another number of fields than the header, a bad onset (NaN
/// text, negative), a fault label on a run without an onset, or no runs.
std::vector<ManifestRun> read_run_manifest(const std::string& path);

/// The runs of `manifest` (unless empty) with their onsets, then the `repeats` (healthy), each
/// read as load_robot_track reads it (rigid body `body`, up axis `up`, the tracker's `pivot`).
/// Throws InputError for a bad manifest or run.
std::vector<LabelledTrack> load_labelled_runs(const std::string& manifest,
                                              const std::vector<std::string>& repeats,
                                              const std::string& body, UpAxis up,
                                              const TrackingCalibration& pivot);

}  // namespace foresight
