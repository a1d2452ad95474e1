#include "cli/detect_shared.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "cli/plotting.hpp"
#include "cli/verbs.hpp"
#include "detect/swarm_detector.hpp"
#include "foresight/core/error.hpp"
#include "foresight/model/scene.hpp"
#include "foresight/track/floor_track.hpp"
#include "io/atomic_file.hpp"
#include "io/shipped_files.hpp"

namespace foresight::cli {
namespace {

constexpr const char* kPlotScript = "scripts/plot_figures.py";

std::string plot_script() {
  std::string script = shipped_path(kPlotScript);
  if (!std::filesystem::is_regular_file(script))
    throw InputError::in_file(script, "--figures: the plotting script is missing");
  return script;
}

}  // namespace

void add_tracking_flags(CLI::App& cmd, DetectorFlags& f, std::vector<std::string>* bodies) {
  if (bodies != nullptr) {
    *bodies = {f.body};
    cmd.add_option("--body", *bodies,
                   "rigid body to watch (repeatable with --follow, or 'all': every body of the "
                   "stream; the name of a pose CSV's one body)")
        ->capture_default_str();
  } else {
    cmd.add_option("--body", f.body, "rigid body of a Motive export (ignored for a pose CSV)")
        ->capture_default_str();
  }
  cmd.add_option("--up", f.up, "Motive's up axis: y (Motive default) or z")
      ->check(CLI::IsMember({"y", "z"}))
      ->capture_default_str();
  cmd.add_option("--max-gap", f.choices.max_gap_s,
                 "longest tracking gap bridged by interpolation (s)")
      ->capture_default_str();
  cmd.add_option("--position-noise", f.choices.position_noise_m,
                 "the tracking's position noise sigma, added to every predicted observation "
                 "(m; default: the calibration's)");
  add_int_option(cmd, "--samples", f.choices.samples, "rollouts per prediction");
}

void add_swarm_flags(CLI::App& cmd, SwarmFlags& f) {
  cmd.add_flag("--swarm", f.swarm,
               "the --body bodies are the robots of one swarm: each window predicts every robot "
               "from its tracked pose at the window's start, accounting for the others (see "
               "--neighbours); the table and CSV gain a body column. One --body is a swarm of "
               "one (the windows of detect). --body all (not with --follow): every rigid body "
               "whose tracked positions span at least 5 cm over the run, so that a static "
               "marker set such as 'arena' is not taken for a robot; name the robots with "
               "--body to choose otherwise. A robot lost by the tracker has its windows "
               "skipped (lost), the others taking it as an obstacle at its last known pose");
  cmd.add_option("--neighbours", f.neighbours,
                 "with --swarm: how a robot's prediction sees the others: replayed (they move "
                 "along their tracked paths through the window; the default) or simulated "
                 "(simulated too, from their tracked poses at its start)");
}

NeighbourModel neighbour_model(const SwarmFlags& f) {
  if (f.neighbours.empty()) return kDefaultNeighbourModel;
  if (!f.swarm) throw InputError("--neighbours: is for a swarm (--swarm)");
  try {
    return parse_neighbour_model(f.neighbours);
  } catch (const FieldError&) {
    throw InputError("--neighbours: must be replayed or simulated, got '" + f.neighbours + "'");
  }
}

void require_swarm_bodies(const std::vector<std::string>& bodies) {
  for (const std::string& b : bodies) {
    if (b == "all" && bodies.size() > 1)
      throw InputError("--body all: takes every robot; name no other");
    if (b.empty()) throw InputError("--body: a body name is empty");
  }
  check_swarm_bodies(bodies);
}

void add_window_flags(CLI::App& cmd, DetectorFlags& f) {
  add_int_option(cmd, "--smooth", f.choices.smooth_windows,
                 "windows in the moving average of the distance");
  cmd.add_option("--score", f.score, "score the threshold applies to")
      ->check(CLI::IsMember({"distance", "smoothed", "mahalanobis", "surprise"}))
      ->capture_default_str();
  cmd.add_option("--threshold", f.choices.threshold,
                 "fault when the score is >= this (metres for distance and smoothed; decades of "
                 "-log10 p for surprise, whose default comes from --false-alarm-rate; default " +
                     number_text(kDefaultDistanceThresholdM) + " m for distance, " +
                     number_text(kDefaultSmoothedThresholdM) + " m for smoothed, " +
                     number_text(kDefaultMahalanobisThreshold) + " for mahalanobis)");
  cmd.add_option("--false-alarm-rate", f.choices.false_alarm_rate_per_h,
                 "false alarms per hour of healthy run that the surprise threshold allows "
                 "(default " +
                     number_text(kDefaultFalseAlarmRatePerH) + ")");
}

DetectorSettings detector_settings(const DetectorFlags& f, std::uint64_t seed, int threads,
                                   const Calibration& calibration) {
  DetectorChoices c = f.choices;
  c.score = parse_detection_score(f.score);
  c.seed = seed;
  c.threads = threads;
  return foresight::detector_settings(c, calibration.spread);
}

DetectorSettings run_detector_settings(const DetectorFlags& flags, std::uint64_t seed, int threads,
                                       const Scene& scene, const std::optional<double>& start_s,
                                       bool keep_endpoints) {
  DetectorSettings settings = detector_settings(flags, seed, threads, scene.calibration);
  settings.start_s = start_s;
  settings.keep_endpoints = keep_endpoints;
  validate(settings);
  warn_about_threshold(flags, settings, scene.fidelity);
  return settings;
}

void warn_about_threshold(const DetectorFlags& f, const DetectorSettings& s,
                          const Fidelity& fidelity) {
  const std::string caveat =
      default_threshold_caveat(s.score, s.threshold, f.choices.threshold.has_value(), s.period_s,
                               fidelity.preset, fidelity.name);
  if (!caveat.empty()) defer_warning(caveat);
}

RobotTrack load_track(const std::string& path, const DetectorFlags& f,
                      const TrackingCalibration& pivot) {
  return load_robot_track(path, f.body, parse_up_axis(f.up), pivot);
}

std::vector<std::string> write_outputs(const std::string& kind, const std::string& figures_dir,
                                       const std::function<nlohmann::json()>& figure_data,
                                       const std::string& out_csv,
                                       const std::function<std::string()>& csv, nlohmann::json& j) {
  StagedOutputs outputs;  // the figures and the CSV appear together or not at all
  std::vector<std::string> figures;
  if (!out_csv.empty()) outputs.file(out_csv, csv());
  if (!figures_dir.empty()) {
    figures = write_figures(kind, figure_data(), figures_dir, outputs);
    j["figures"] = figures;
  }
  outputs.commit();
  return figures;
}

void print_outcome(bool json, const nlohmann::json& j, const std::function<void()>& print_text,
                   const std::vector<std::string>& written) {
  if (json) {
    print_json(j);
    return;
  }
  print_text();
  for (const std::string& f : written) std::printf("wrote %s\n", f.c_str());
}

void require_figures_possible(const std::string& dir) {
  if (dir.empty()) throw InputError("--figures: the directory name is empty");
  try {
    require_writable_directory(dir);
  } catch (const InputError& e) {
    throw InputError(std::string("--figures: ") + e.what());
  }
  plot_script();
  try {
    plotting_python();
  } catch (const InputError& e) {
    throw InputError(std::string("--figures: ") + e.what());
  }
}

std::vector<std::string> write_figures(const std::string& kind, const nlohmann::json& data,
                                       const std::string& dir, StagedOutputs& outputs) {
  namespace fs = std::filesystem;
  require_figures_possible(dir);
  const std::string tmp = outputs.directory(dir);
  nlohmann::json tagged = data;
  tagged["figure_kind"] = kind;
  const std::string data_file = (fs::path(tmp) / (kind + "_data.json")).string();
  write_file_atomically(data_file, tagged.dump() + "\n");
  const int rc = run_program({plotting_python(), plot_script(), kind, data_file, tmp}, false);
  if (rc != 0) {
    throw InputError::in_file(plot_script(), "--figures: the plotting script failed (exit " +
                                                 std::to_string(rc) + ", see above)");
  }
  std::vector<std::string> written;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(tmp, ec))
    written.push_back((fs::path(dir) / e.path().filename()).string());
  if (ec) throw InputError::in_file(dir, "--figures: cannot write: " + ec.message());
  std::sort(written.begin(), written.end());
  return written;
}

namespace {
// A first column of at least 12 characters and a space (printf's "%-12s ", without its limit).
std::string padded_column(const std::string& text) {
  return text + std::string(text.size() < 12 ? 12 - text.size() : 0, ' ') + ' ';
}
}  // namespace

std::string window_text_header(const std::string* body_column) {
  char b[256];
  std::snprintf(b, sizeof b, "%6s %8s %8s %11s %11s %11s %9s  %s", "window", "t0_s", "t1_s",
                "distance_m", "smoothed_m", "mahalanobis", "p_value", "fault");
  return body_column ? padded_column(*body_column) + b : std::string(b);
}

std::string window_text_row(const DetectionWindow& w, const std::string* body) {
  const std::string row = body ? padded_column(*body) : std::string();
  char b[256];
  if (w.skipped) {
    std::snprintf(b, sizeof b, "%6d %8.2f %8.2f  skipped: ", w.index, w.t0_s, w.t1_s);
    return row + b + w.skip_reason;
  }
  std::snprintf(b, sizeof b, "%6d %8.2f %8.2f %11.4f %11.4f %11.2f %9.2g  %s", w.index, w.t0_s,
                w.t1_s, w.distance_m, w.smoothed_m, w.mahalanobis, w.p_value,
                w.fault ? "FAULT" : "-");
  return row + b;
}

}  // namespace foresight::cli
