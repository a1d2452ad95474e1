// The run manifest (see detect/run_manifest.hpp).
#include "detect/run_manifest.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "foresight/core/error.hpp"
#include "io/csv_reader.hpp"

namespace foresight {
namespace {

constexpr const char* kManifestHeader = "file,fault_onset_s";
constexpr const char* kLabelledManifestHeader = "file,fault_onset_s,fault";

ManifestRun manifest_row(const io::CsvReader& in, const std::vector<std::string>& fields,
                         const std::filesystem::path& dir, bool labelled) {
  const std::size_t expected = labelled ? 3 : 2;
  if (fields.size() != expected) {
    throw InputError::at_line(in.path(), in.line(),
                              "row has " + std::to_string(fields.size()) + " fields, expected " +
                                  std::to_string(expected) + " (" +
                                  (labelled ? kLabelledManifestHeader : kManifestHeader) + ")");
  }
  ManifestRun run;
  run.line = in.line();
  const std::string file = io::trimmed(fields[0]);
  if (file.empty()) throw InputError::at_line(in.path(), in.line(), "file name is empty");
  const std::filesystem::path p(file);
  run.file = p.is_absolute() ? file : (dir / p).lexically_normal().string();
  const std::string onset = io::trimmed(fields[1]);
  if (!onset.empty()) {
    const double t = in.number(onset, "fault_onset_s");
    if (t < 0.0) throw InputError::at_line(in.path(), in.line(), "fault_onset_s is negative");
    run.onset_s = t;
  }
  run.fault = labelled ? io::trimmed(fields[2]) : "";
  if (run.fault.empty()) run.fault = run.onset_s ? "unlabelled" : "none";
  if (std::any_of(run.fault.begin(), run.fault.end(),
                  [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
    throw InputError::at_line(in.path(), in.line(),
                              "the fault label holds a line break or another control character");
  if (!run.onset_s && run.fault != "none")
    throw InputError::at_line(in.path(), in.line(), "a fault without an onset");
  return run;
}

}  // namespace

std::vector<ManifestRun> read_run_manifest(const std::string& path) {
  io::CsvReader in(path);
  std::vector<std::string> fields;
  if (!in.next(fields)) throw InputError::in_file(in.path(), "file is empty");
  std::string header;
  for (std::size_t i = 0; i < fields.size(); ++i) header += (i ? "," : "") + io::trimmed(fields[i]);
  const bool labelled = header == kLabelledManifestHeader;
  if (header != kManifestHeader && !labelled) {
    throw InputError::at_line(in.path(), in.line(),
                              "header is '" + header + "', expected '" + kManifestHeader +
                                  "' or '" + kLabelledManifestHeader + "'");
  }
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  std::vector<ManifestRun> runs;
  std::map<std::string, long> listed;  // each run's file, and the line that lists it
  while (in.next(fields)) {
    if (io::is_blank_line(fields)) continue;
    runs.push_back(manifest_row(in, fields, dir, labelled));
    // A run listed twice would count twice: refused, its file by what it is, not its spelling.
    std::error_code ec;
    const std::filesystem::path canonical = std::filesystem::weakly_canonical(runs.back().file, ec);
    const std::string key = ec ? runs.back().file : canonical.string();
    if (const auto [at, fresh] = listed.emplace(key, in.line()); !fresh) {
      throw InputError::at_line(in.path(), in.line(),
                                "the run " + runs.back().file + " is listed twice (line " +
                                    std::to_string(at->second) + ")");
    }
  }
  in.require_final_line_break();
  if (runs.empty()) throw InputError::in_file(in.path(), "the manifest lists no runs");
  return runs;
}

std::vector<LabelledTrack> load_labelled_runs(const std::string& manifest,
                                              const std::vector<std::string>& repeats,
                                              const std::string& body, UpAxis up,
                                              const TrackingCalibration& pivot) {
  std::vector<LabelledTrack> runs;
  if (!manifest.empty()) {
    for (const ManifestRun& m : read_run_manifest(manifest))
      runs.push_back({load_robot_track(m.file, body, up, pivot), m.onset_s});
  }
  for (const std::string& file : repeats)
    runs.push_back({load_robot_track(file, body, up, pivot), std::nullopt});
  return runs;
}

}  // namespace foresight
