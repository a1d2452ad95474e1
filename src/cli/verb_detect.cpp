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
#include "detect/swarm_detector.hpp"
#include "detect/window_fields.hpp"
#include "foresight/core/error.hpp"
#include "foresight/detect/alarms.hpp"
#include "foresight/detect/detector.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "foresight/track/floor_track.hpp"
#include "foresight/track/track_stream.hpp"
#include "io/atomic_file.hpp"
#include "study/swarm_figure_data.hpp"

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
  SwarmFlags swarm;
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
  std::printf("%s: %zu windows of %.3g s, %d rollouts each (fidelity %s, seed %llu)\n",
              run.source.c_str(), run.windows.size(), s.period_s, s.samples,
              scene.fidelity.name.c_str(), static_cast<unsigned long long>(s.seed));
  std::printf("%s\n", fault_rule_text(s).c_str());
  std::printf("%s\n", window_text_header(nullptr).c_str());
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

/// The scene and the settings of a detection run.
struct DetectSetup {
  Scene scene;
  DetectorSettings settings;
};

/// What detect and detect --swarm check and make alike before reading the run: the outputs
/// writable, the onset finite, the scene, and the settings validated (the predicted endpoints
/// kept only for the figures), with the warnings the scene and the settings call for on stderr.
DetectSetup detect_setup(const DetectOptions& o) {
  if (!o.out_csv.empty()) require_writable(o.out_csv);
  if (!o.figures_dir.empty()) require_figures_possible(o.figures_dir);
  if (o.onset_s && !std::isfinite(*o.onset_s)) throw InputError("--onset: must be finite");
  DetectSetup s{load_scene(o.common), {}};
  warn_without_process_noise(s.scene);
  s.settings = run_detector_settings(o.detector, o.common.seed, o.common.threads, s.scene,
                                     o.start_s, !o.figures_dir.empty());
  return s;
}

/// What detect's figures draw their decision region with: the circle and ellipse at the
/// threshold applied, or at the default of the other kind.
nlohmann::json detect_figure_context(const Scene& scene, const DetectorSettings& settings) {
  return figure_context(scene.arena.radius_m,
                        decision_region(settings.score, settings.threshold,
                                        kDefaultDistanceThresholdM, kDefaultMahalanobisThreshold));
}

void print_swarm_text(const SwarmDetectionRun& run, const Scene& scene, double wall_s) {
  const DetectorSettings& s = run.settings;
  std::printf(
      "%s: a swarm of %zu robots, %zu windows of %.3g s, %d rollouts each, neighbours %s "
      "(fidelity %s, seed %llu)\n",
      run.source.c_str(), run.bodies.size(), run.robots[0].windows.size(), s.period_s, s.samples,
      to_string(run.neighbours).c_str(), scene.fidelity.name.c_str(),
      static_cast<unsigned long long>(s.seed));
  std::printf("%s\n", fault_rule_text(s).c_str());
  const std::string body_column = kBodyColumn;
  std::printf("%s\n", window_text_header(&body_column).c_str());
  for (std::size_t i = 0; i < run.robots[0].windows.size(); ++i)
    for (std::size_t k = 0; k < run.robots.size(); ++k)
      std::printf("%s\n", window_text_row(run.robots[k].windows[i], &run.bodies[k]).c_str());
  for (std::size_t k = 0; k < run.robots.size(); ++k) {
    const std::optional<double>& alarm = run.robots[k].first_alarm_s;
    std::printf("%s: %s\n", run.bodies[k].c_str(),
                alarm ? ("fault detected at t = " + seconds(*alarm)).c_str() : "no fault detected");
  }
  std::printf("detection took %.2f s\n", wall_s);
}

/// The robots of `--body all` in a swarm: the bodies of `path` whose tracked positions span at
/// least kStaticBodySpanM (the others are named on stderr as static).
std::vector<std::string> moving_bodies(const std::string& path, BodyStreamOptions options) {
  if (path == "-")
    throw InputError(
        "--body all: with --swarm reads the tracking twice (to tell robots from static bodies): "
        "give a file, not '-', or name the robots");
  options.bodies.clear();
  std::vector<StaticBody> left_out;
  const std::vector<std::string> robots =
      moving_bodies(*open_body_stream(path, options), &left_out);
  for (const StaticBody& b : left_out)
    std::fprintf(stderr,
                 "detect: --body all: '%s' is left out: its tracked positions span %.1f mm, less "
                 "than the %.0f mm of a robot that moves (a static body)\n",
                 b.name.c_str(), b.span_m * 1e3, kStaticBodySpanM * 1e3);
  return robots;
}

/// detect --swarm on a recorded run.
void run_swarm_detect(const DetectOptions& o, NeighbourModel neighbours) {
  require_swarm_bodies(o.bodies);
  const DetectSetup setup = detect_setup(o);
  const Scene& scene = setup.scene;
  const DetectorSettings& settings = setup.settings;
  const auto simulator = make_simulator(scene);
  BodyStreamOptions options;
  options.up = parse_up_axis(o.detector.up);
  options.pivot = scene.calibration.tracking;
  options.bodies = o.bodies[0] == "all" ? moving_bodies(o.tracking, options) : o.bodies;
  const std::unique_ptr<BodyStream> stream = open_body_stream(o.tracking, options);
  if (stream->format() == "poses" && options.bodies.size() > 1) {
    throw InputError::in_file(stream->source(), "--swarm: a pose CSV holds one body, not the " +
                                                    std::to_string(options.bodies.size()) +
                                                    " of --body");
  }
  // For the figures, each robot's observed path, sampled as its frames stream past.
  std::vector<ObservedPath> observed(options.bodies.size());
  SwarmStreamObserver observer;
  if (!o.figures_dir.empty())
    observer.on_frame = [&](std::size_t robot, double t, const Pose2& p) {
      observed[robot].add(t, p);
    };
  const auto t0 = std::chrono::steady_clock::now();
  const SwarmDetectionRun run =
      detect_swarm(*simulator, *stream, options.bodies, settings, neighbours, observer);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json j = settings_json(o.common, scene);
  j["tracking"] = run.source;
  j["swarm"] = true;
  j["pivot_m"] = {scene.calibration.tracking.pivot_x_m, scene.calibration.tracking.pivot_y_m};
  j["fidelity"] = scene.fidelity.name;
  add_swarm_run_json(j, run, false, o.onset_s);
  j["wall_time_s"] = wall_s;
  const auto figure_data = [&] {
    nlohmann::json data = j;
    std::vector<nlohmann::json> paths;
    for (ObservedPath& path : observed) paths.push_back(path.take());
    add_swarm_figure_data(data, run, std::move(paths), detect_figure_context(scene, settings));
    return data;
  };
  const std::vector<std::string> written = write_outputs(
      "detect_swarm", o.figures_dir, figure_data, o.out_csv, [&] { return swarm_windows_csv(run); },
      j);
  print_outcome(
      o.common.json, j, [&] { print_swarm_text(run, scene, wall_s); }, written);
}

void run_detect(DetectOptions o) {
  const NeighbourModel neighbours = neighbour_model(o.swarm);
  if (!o.follow.follow && o.follow.serve)
    throw InputError("--serve: serves a live run's page: it needs --follow");
  if (o.follow.follow) {
    if (!o.out_csv.empty() || !o.figures_dir.empty())
      throw InputError(
          "--follow prints each window as it closes: --out and --figures are for a recorded "
          "run (detect without --follow)");
    run_follow({o.common, o.detector, o.bodies, o.tracking, o.start_s, o.onset_s, o.follow,
                o.swarm.swarm, neighbours});
    return;
  }
  if (o.swarm.swarm) {
    run_swarm_detect(o, neighbours);
    return;
  }
  if (o.bodies.size() != 1 || o.bodies[0] == "all")
    throw InputError(
        "--body: detect watches one body of a recording; --swarm or --follow watch several");
  o.detector.body = o.bodies[0];
  const DetectSetup setup = detect_setup(o);
  const Scene& scene = setup.scene;
  const DetectorSettings& settings = setup.settings;
  const auto simulator = make_simulator(scene);
  const std::unique_ptr<TrackStream> track = open_track_stream(
      o.tracking, o.detector.body, parse_up_axis(o.detector.up), scene.calibration.tracking);
  // The run is read frame by frame; only what the outputs need is kept: the windows, and for
  // the figures the sampled observed path and the predicted endpoints (detect_setup).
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
    data["figure"] = detect_figure_context(scene, settings);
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
  add_swarm_flags(*cmd, o->swarm);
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
