#include "suite/bench_data.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>

#include "foresight/core/error.hpp"
#include "foresight/track/floor_track.hpp"

namespace foresight {
namespace {

namespace fs = std::filesystem;

constexpr const char* kTrackingSuffix = ".tracking.csv";

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// The tracking files of `dir` whose names start with `prefix`, sorted by name.
std::vector<fs::path> tracking_files(const fs::path& dir, const std::string& prefix) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file(ec) && ends_with(name, kTrackingSuffix) && name.rfind(prefix, 0) == 0)
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<BenchRun> load_runs(const std::vector<fs::path>& files, const std::string& body,
                                UpAxis up, const TrackingCalibration& pivot) {
  std::vector<BenchRun> runs;
  for (const fs::path& f : files) {
    BenchRun run;
    run.track = load_robot_track(f.string(), body, up, pivot);
    run.onset_s = fault_onset_from_name(f.filename().string());
    runs.push_back(std::move(run));
  }
  return runs;
}

}  // namespace

std::optional<double> fault_onset_from_name(const std::string& file_name) {
  static const std::regex pattern("fault_at_([0-9]+(\\.[0-9]+)?)s");
  std::smatch m;
  if (!std::regex_search(file_name, m, pattern)) return std::nullopt;
  return std::stod(m[1].str());
}

BenchData load_bench_data(const std::string& directory, const std::string& body, UpAxis up,
                          const TrackingCalibration& pivot, const std::string& manifest) {
  std::error_code ec;
  if (!fs::is_directory(directory, ec))
    throw InputError::in_file(
        directory, "not a directory (expected a data directory with repeats/ and long/)");
  // The manifest first: a bad one is refused before any tracking file is read.
  const std::vector<ManifestRun> listed =
      manifest.empty() ? std::vector<ManifestRun>{} : read_run_manifest(manifest);
  BenchData data;
  data.directory = directory;
  data.manifest = manifest;
  const fs::path dir(directory);
  data.repeats = load_runs(tracking_files(dir / "repeats", "healthy_"), body, up, pivot);
  if (manifest.empty()) {
    data.long_runs = load_runs(tracking_files(dir / "long", ""), body, up, pivot);
  } else {
    for (const ManifestRun& m : listed)
      data.long_runs.push_back({load_robot_track(m.file, body, up, pivot), m.onset_s});
  }
  if (data.repeats.empty() && data.long_runs.empty())
    throw InputError::in_file(
        directory, "no runs: expected repeats/healthy_*.tracking.csv or long/*.tracking.csv");
  return data;
}

}  // namespace foresight
