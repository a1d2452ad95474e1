#pragma once
/// \file A manifest of recorded runs with known fault onsets: `file,fault_onset_s`, one run a line,
/// the onset empty for a healthy run.
#include <optional>
#include <string>
#include <vector>

namespace foresight {

/// One run of a manifest.
struct ManifestRun {
  std::string file;               ///< the tracking file (relative paths resolved)
  std::optional<double> onset_s;  ///< fault onset on the run clock; unset: a healthy run
  long line = 0;                  ///< line of the manifest that names it
};

/// Reads a manifest CSV: header `file,fault_onset_s`, then one run a line, the onset empty for
/// a healthy run. Relative file paths are taken from the manifest's directory. Blank lines are
/// skipped. Throws InputError `file:line: what` for an empty or binary file, a wrong header, a
/// row without two fields, a bad onset (NaN text, negative), or no runs.
std::vector<ManifestRun> read_run_manifest(const std::string& path);

}  // namespace foresight
