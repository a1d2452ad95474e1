#pragma once
/// \file The recorded data the suite's accuracy columns are measured against: a directory laid out
/// like ../shared/data/recorded/ (repeats/healthy_*.tracking.csv, long/*.tracking.csv), or its
/// repeats with the long runs of a run manifest (file,fault_onset_s[,fault]; run_manifest.hpp).
#include <optional>
#include <string>
#include <vector>

#include "detect/roc.hpp"
#include "detect/run_manifest.hpp"
#include "foresight/model/calibration.hpp"
#include "foresight/track/floor_track.hpp"
#include "foresight/track/tracked_pose.hpp"

namespace foresight {

/// One recorded run of a bench data directory (its track's source is the file), with its fault
/// onset (unset: healthy).
using BenchRun = LabelledTrack;

/// The recorded data the accuracy columns are measured against.
struct BenchData {
  std::string directory;
  std::vector<BenchRun> repeats;    ///< repeats/healthy_*.tracking.csv, by file name
  std::vector<BenchRun> long_runs;  ///< the manifest's runs in its order, else long/*.tracking.csv
  /// The manifest the long runs and their onsets came from; "" when they came from long/ with
  /// their onsets from the file names (fault_onset_from_name).
  std::string manifest;
};

/// The fault onset in a run's file name: N for a name holding `fault_at_<N>s` (N a decimal
/// number of seconds), unset for any other name (a healthy run).
std::optional<double> fault_onset_from_name(const std::string& file_name);

/// Reads a data directory: every repeats/healthy_*.tracking.csv, and as the long runs either the
/// runs of the manifest `manifest` with its onsets (when not "") or every long/*.tracking.csv
/// with the onsets of their file names; each through load_robot_track (Motive CSV with rigid
/// body `body` and up axis `up`, or pose CSV), moved from the tracked pivot to the robot centre
/// with `pivot`. Throws InputError when the directory does not exist or holds no run, for a bad
/// manifest (`file:line: what`, before any tracking file is read) and for any bad file.
BenchData load_bench_data(const std::string& directory, const std::string& body, UpAxis up,
                          const TrackingCalibration& pivot, const std::string& manifest = "");

}  // namespace foresight
