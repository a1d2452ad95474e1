// `foresight detect`: run-time fault detection over a tracked run (see
// foresight/detect/detector.hpp).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "cli/detect_follow.hpp"
#include "cli/detect_shared.hpp"
#include "cli/verbs.hpp"
#include "detect/window_fields.hpp"
#include "foresight/core/error.hpp"
#include "foresight/detect/alarms.hpp"
#include "foresight/detect/detector.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "foresight/track/floor_track.hpp"
#include "foresight/track/track_stream.hpp"
#include "io/atomic_file.hpp"

namespace foresight::cli {
namespace {
namespace detect_verb {

struct DetectOptions {
  CommonOptions common;
  DetectorFlags detector;
  std::string tracking;
  std::optional<double> start_s;
  std::optional<double> onset_s;
  std::string out_csv;
  std::string figures_dir;
  std::vector<std::string> bodies;
  FollowFlags follow;
};

nlohmann::json result_json(const DetectOptions& o, const Scene& scene, const DetectionRun& run,
                           bool endpoints) {
  nlohmann::json j = settings_json(o.common, scene);
  j["tracking"] = run.source;
  j["body"] = o.detector.body;
  j["pivot_m"] = {scene.calibration.tracking.pivot_x_m, scene.calibration.tracking.pivot_y_m};
  j["fidelity"] = scene.fidelity.name;
  add_detection_run_json(j, run, endpoints, o.onset_s);
  return j;
}

std::string seconds(double t) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f s", t);
  return b;
}

void print_text(const DetectionRun& run, const nlohmann::json& j, const Scene& scene,
                double wall_s) {
  const DetectorSettings& s = run.settings;
  const bool metres = score_in_metres(s.score);
  std::printf("%s: %zu windows of %.3g s, %d rollouts each (fidelity %s, seed %llu)\n",
              run.source.c_str(), run.windows.size(), s.period_s, s.samples,
              scene.fidelity.name.c_str(), static_cast<unsigned long long>(s.seed));
  const std::string what =
      s.score == DetectionScore::distance ? "the distance to the predicted mean"
      : s.score == DetectionScore::smoothed
          ? "the distance averaged over the last " + std::to_string(s.smooth_windows) + " windows"
      : s.score == DetectionScore::mahalanobis ? "the Mahalanobis distance"
                                               : "the surprise -log10(p-value)";
  std::printf("fault flag: %s >= %.4g%s", what.c_str(), s.threshold, metres ? " m" : "");
  if (s.score == DetectionScore::surprise)
    std::printf(" (p-value <= %.3g)", std::pow(10.0, -s.threshold));
  std::printf("\n%s\n", window_text_header(nullptr).c_str());
  for (const DetectionWindow& w : run.windows)
    std::printf("%s\n", window_text_row(w, nullptr).c_str());
  if (run.first_alarm_s) {
    std::printf("fault detected at t = %s", seconds(*run.first_alarm_s).c_str());
    if (!j["onset_s"].is_null()) {
      const double onset = j["onset_s"].get<double>();
      if (!j["latency_s"].is_null()) {
        std::printf(": %s after the fault onset at %s",
                    seconds(j["latency_s"].get<double>()).c_str(), seconds(onset).c_str());
      }
      const int early = j["false_alarms_before_onset"].get<int>();
      if (early > 0) std::printf(" (%d false alarm(s) before the onset)", early);
    }
    std::printf("\n");
  } else {
    std::printf("no fault detected\n");
  }
  std::printf("detection took %.2f s\n", wall_s);
}

/// Progress on stderr, when it is a terminal: windows done, run time reached, share of the file
/// read; redrawn at most every 0.2 s on one line, which is cleared at the end.
class Progress {
 public:
  Progress() : shown_(::isatty(STDERR_FILENO) == 1) {}
  ~Progress() {
    if (drawn_) std::fprintf(stderr, "\r%*s\r", 72, "");
  }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void update(const DetectionWindow& w, double fraction_read) {
    if (!shown_) return;
    const auto now = std::chrono::steady_clock::now();
    if (drawn_ && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    drawn_ = true;
    std::fprintf(stderr, "\rdetect: window %d, t = %.1f s, %3.0f%% of the file read", w.index,
                 w.t1_s, 100.0 * fraction_read);
    std::fflush(stderr);
  }

 private:
  bool shown_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_;
};

void run_detect(DetectOptions o) {
  if (o.follow.follow) {
    if (!o.out_csv.empty() || !o.figures_dir.empty())
      throw InputError(
          "--follow prints each window as it closes: --out and --figures are for a recorded "
          "run (detect without --follow)");
    run_follow({o.common, o.detector, o.bodies, o.tracking, o.start_s, o.onset_s, o.follow});
    return;
  }
  if (o.bodies.size() != 1 || o.bodies[0] == "all")
    throw InputError("--body: detect watches one body of a recording; --follow watches several");
  o.detector.body = o.bodies[0];
  if (!o.out_csv.empty()) require_writable(o.out_csv);
  if (!o.figures_dir.empty()) require_figures_possible(o.figures_dir);
  if (o.onset_s && !std::isfinite(*o.onset_s)) throw InputError("--onset: must be finite");
  const Scene scene = load_scene(o.common);
  warn_without_process_noise(scene);
  DetectorSettings settings =
      detector_settings(o.detector, o.common.seed, o.common.threads, scene.calibration);
  settings.start_s = o.start_s;
  validate(settings);
  warn_about_threshold(o.detector, settings, scene.fidelity);
  const auto simulator = make_simulator(scene);
  const std::unique_ptr<TrackStream> track = open_track_stream(
      o.tracking, o.detector.body, parse_up_axis(o.detector.up), scene.calibration.tracking);
  // The run is read frame by frame; only what the outputs need is kept: the windows, and for
  // the figures the sampled observed path and the predicted endpoints.
  settings.keep_endpoints = !o.figures_dir.empty();
  ObservedPath observed;
  DetectionObserver observer;
  if (!o.figures_dir.empty())
    observer.on_frame = [&](double t, const Pose2& p) { observed.add(t, p); };
  const auto t0 = std::chrono::steady_clock::now();
  DetectionRun run;
  {
    Progress progress;
    observer.on_window = [&](const DetectionWindow& w, double f) { progress.update(w, f); };
    run = detect(*simulator, *track, settings, observer);
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::json j = result_json(o, scene, run, false);
  j["wall_time_s"] = wall_s;
  const auto figure_data = [&] {
    nlohmann::json data = result_json(o, scene, run, true);
    data["observed_path"] = observed.take();
    add_predicted_paths(data, *simulator, run);
    // The circle and ellipse at the threshold applied, or at the default of the other kind.
    data["figure"] =
        figure_context(scene.arena.radius_m,
                       decision_region(settings.score, settings.threshold,
                                       kDefaultDistanceThresholdM, kDefaultMahalanobisThreshold));
    return data;
  };
  const std::vector<std::string> figures = write_outputs(
      "detect", o.figures_dir, figure_data, o.out_csv, [&] { return windows_csv(run.windows); }, j);
  print_outcome(
      o.common.json, j, [&] { print_text(run, j, scene, wall_s); }, figures);
}

void add_detect_verb(CLI::App& app) {
  auto [cmd, o] = add_model_verb<DetectOptions>(
      app, "detect", "run-time fault detection over a tracked run: predict each period, compare",
      run_detect);
  cmd->add_option("--tracking", o->tracking,
                  "Motive CSV export, pose CSV or frame lines of the run ('-': standard input)")
      ->required();
  add_tracking_flags(*cmd, o->detector, &o->bodies);
  add_follow_flags(*cmd, o->follow);
  cmd->add_option("--period", o->detector.choices.period_s,
                  "re-initialisation period and prediction horizon (s)")
      ->capture_default_str();
  add_window_flags(*cmd, o->detector);
  cmd->add_option("--start", o->start_s, "start of the first window (s; default: first frame)");
  cmd->add_option("--onset", o->onset_s,
                  "known fault onset (s): report the detection latency and mark it in figures");
  add_output_flags(*cmd, o->out_csv, "write the windows to FILE.csv", &o->figures_dir,
                   "the trajectory and score figures");
}

const bool kRegistered = register_verb(40, add_detect_verb);

}  // namespace detect_verb
}  // namespace

}  // namespace foresight::cli
