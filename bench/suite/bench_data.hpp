#pragma once
/// \file The recorded data the suite's accuracy columns are measured against: a directory laid out
/// like ../shared/data/recorded/ (repeats/healthy_*.tracking.csv, long/*.tracking.csv).
#include <optional>
#include <string>
#include <vector>

#include "foresight/detect/roc.hpp"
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
  std::vector<BenchRun> long_runs;  ///< long/*.tracking.csv, by file name
};

/// The fault onset in a run's file name: N for a name holding `fault_at_<N>s` (N a decimal
/// number of seconds), unset for any other name (a healthy run).
std::optional<double> fault_onset_from_name(const std::string& file_name);

/// Reads a data directory: every repeats/healthy_*.tracking.csv and long/*.tracking.csv through
/// load_robot_track (Motive CSV with rigid body `body` and up axis `up`, or pose CSV), moved
/// from the tracked pivot to the robot centre with `pivot`. Throws InputError when the
/// directory does not exist or holds neither kind of run, and for any bad file.
BenchData load_bench_data(const std::string& directory, const std::string& body, UpAxis up,
                          const TrackingCalibration& pivot);

}  // namespace foresight
