// `foresight detect --follow` (see detect_follow.hpp).
#include "cli/detect_follow.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "serve/live_server.hpp"
#include "core/checks.hpp"
#include "detect/live_monitor.hpp"
#include "detect/swarm_detector.hpp"
#include "foresight/core/error.hpp"
#include "foresight/detect/alarms.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "foresight/track/floor_track.hpp"
#include "io/interrupt_cleanup.hpp"
#include "track/body_stream.hpp"

namespace foresight::cli {
namespace {

/// Longest quiet time accepted (s).
constexpr double kMaxQuietS = 86400.0;

double unix_time_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

/// One record on stdout, flushed at once: a consumer sees each verdict as it is made, and a
/// slow one holds the run back rather than losing records.
void write_record(const std::string& line) {
  std::fwrite(line.data(), 1, line.size(), stdout);
  std::fputc('\n', stdout);
  std::fflush(stdout);
}

/// The bodies asked for: {"all"} gives every body (an empty selection).
std::vector<std::string> selection(const std::vector<std::string>& bodies) {
  bool all = false;
  for (const std::string& b : bodies) all = all || b == "all";
  if (!all) return bodies;
  if (bodies.size() > 1) throw InputError("--body all: watches every body; name no other");
  return {};
}

}  // namespace

void add_follow_flags(CLI::App& cmd, FollowFlags& f) {
  cmd.add_flag("--follow", f.follow,
               "read the tracking as it arrives ('-', a pipe, a FIFO, or a file still being "
               "written) and report each window as it closes; ends at the end of the input, "
               "after --quiet for a file, or at SIGINT/SIGTERM (with a summary, exit 0)");
  cmd.add_option("--quiet", f.quiet_s,
                 "with --follow: a file ends when it has not grown for this long (s)")
      ->capture_default_str();
  cmd.add_option("--lost-after", f.lost_after_s,
                 "with --follow: a body with no frame for this long of the stream's time is "
                 "reported lost (s)")
      ->capture_default_str();
  cmd.add_option("--serve", f.serve,
                 "with --follow: serve a live page of the run at http://HOST:PORT/ (e.g. "
                 "127.0.0.1:8080; ':PORT' is 127.0.0.1): the arena, each robot's track, "
                 "predictions and p-values, and its records as Server-Sent Events at /events");
}

namespace {

/// The settings of a live run (its windows keep no endpoints), validated, with its warnings.
DetectorSettings follow_settings(const FollowRun& r, const Scene& scene) {
  return run_detector_settings(r.detector, r.common.seed, r.common.threads, scene, r.start_s,
                               false);
}

/// The stream of `r`, followed; `stop` ends it.
std::unique_ptr<BodyStream> open_followed(const FollowRun& r, const Scene& scene,
                                          std::atomic<bool>& stop) {
  BodyStreamOptions options;
  options.bodies = selection(r.bodies);
  options.up = parse_up_axis(r.detector.up);
  options.pivot = scene.calibration.tracking;
  options.follow = FollowInput{r.follow.quiet_s, &stop};
  options.live = true;
  options.on_problem = [](const std::string& m) {
    std::fprintf(stderr, "detect: %s\n", m.c_str());
  };
  return open_body_stream(r.tracking, options);
}

/// The stream of a live run (open_followed), which the first SIGINT, SIGTERM or SIGHUP ends (and
/// the run with it, with its summary).
class InterruptibleStream {
 public:
  InterruptibleStream(const FollowRun& r, const Scene& scene) {
    stop_on_interrupt(&stop_);
    try {
      stream_ = open_followed(r, scene, stop_);
    } catch (...) {
      stop_on_interrupt(nullptr);
      throw;
    }
  }
  ~InterruptibleStream() { stop_on_interrupt(nullptr); }
  InterruptibleStream(const InterruptibleStream&) = delete;
  InterruptibleStream& operator=(const InterruptibleStream&) = delete;
  BodyStream& operator*() const { return *stream_; }
  BodyStream* operator->() const { return stream_.get(); }
  /// Whether a signal ended it.
  bool signalled() const { return stop_.load(); }

 private:
  std::atomic<bool> stop_{false};
  std::unique_ptr<BodyStream> stream_;
};

/// Reports each event of a live run as it comes (a JSON record or a line of text, and stderr
/// for bodies lost and found, skipped windows and alarms), counting each body's alarms as
/// run_alarms counts a recorded run's.
class FollowReport {
 public:
  FollowReport(const BodyStream& stream, const DetectorSettings& settings,
               std::optional<double> onset_s, bool json, LiveServer* server)
      : stream_(stream), settings_(settings), onset_s_(onset_s), json_(json), server_(server) {}

  /// Whether the run's records are made (printed with --json, served with --serve).
  bool records() const { return json_ || server_ != nullptr; }

  /// One record: printed with --json, handed to the live page with --serve.
  void record(const nlohmann::json& j) const {
    const std::string line = j.dump();
    if (json_) write_record(line);
    if (server_ != nullptr) server_->publish(line);
  }

  void header(const Scene& scene) const {
    if (json_) return;
    std::printf(
        "%s (%s): windows of %.3g s, %d rollouts each (fidelity %s, seed %llu), %s >= %.4g\n",
        stream_.source().c_str(), stream_.format().c_str(), settings_.period_s, settings_.samples,
        scene.fidelity.name.c_str(), static_cast<unsigned long long>(settings_.seed),
        to_string(settings_.score).c_str(), settings_.threshold);
    const std::string body_column = "body";
    std::printf("%s\n", window_text_header(&body_column).c_str());
    std::fflush(stdout);
  }

  void event(const LiveEvent& e) {
    const std::string& name = stream_.bodies()[e.body];
    if (e.kind != LiveEvent::Kind::window) {
      body_event(e, name);
      return;
    }
    const DetectionWindow& w = *e.window;
    while (alarms_.size() <= e.body) alarms_.emplace_back(onset_s_);
    alarms_[e.body].add(w.t0_s, w.t1_s, w.skipped, w.fault);
    if (records()) {
      nlohmann::json j = window_json(w, false);
      j["event"] = "window";
      j["body"] = name;
      j["decided_at_s"] = unix_time_s();
      // From reading the frame that closed the window to this record.
      j["verdict_latency_s"] =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - e.read_at).count();
      record(j);
    }
    if (!json_) write_record(window_text_row(w, &name));
    if (w.skipped) {  // a gap in the tracking (or a start the model refuses)
      std::fprintf(stderr, "detect: body '%s', window %d (t = %.2f to %.2f s) skipped: %s\n",
                   name.c_str(), w.index, w.t0_s, w.t1_s, w.skip_reason.c_str());
    }
    if (w.fault) {
      std::fprintf(stderr,
                   "detect: ALARM: body '%s', window %d (t = %.2f to %.2f s): %s %.4g >= %.4g\n",
                   name.c_str(), w.index, w.t0_s, w.t1_s, to_string(settings_.score).c_str(),
                   w.score, settings_.threshold);
    }
  }

  /// Says on stderr how many records the live page did not get (its hand-over queue was full).
  void say_what_was_not_served() const {
    if (server_ == nullptr || server_->dropped() == 0) return;
    std::fprintf(stderr, "detect: --serve: %zu record(s) were not served (the page fell behind)\n",
                 server_->dropped());
  }

  /// The latency of body `index` (run_alarms' rule); unset without an alarm after the onset.
  std::optional<double> latency_s(std::size_t index) const {
    return index < alarms_.size() ? alarms_[index].alarms().latency_s : std::nullopt;
  }

 private:
  void body_event(const LiveEvent& e, const std::string& name) const {
    const bool lost = e.kind == LiveEvent::Kind::lost;
    std::fprintf(stderr, "detect: body '%s' %s (its last frame at t = %.3f s; stream at %.3f s)\n",
                 name.c_str(), lost ? "lost" : "tracked again", e.last_frame_s, e.stream_s);
    if (!records()) return;
    record(nlohmann::json{{"event", lost ? "lost" : "found"},
                          {"body", name},
                          {"last_frame_s", e.last_frame_s},
                          {"stream_s", e.stream_s},
                          {"decided_at_s", unix_time_s()}});
  }

  const BodyStream& stream_;
  const DetectorSettings& settings_;
  std::optional<double> onset_s_;
  bool json_;
  LiveServer* server_;
  std::vector<AlarmTally> alarms_;
};

/// What a live run's first and last records both say of it: its settings, stream and onset.
nlohmann::json follow_settings_json(const FollowRun& r, const Scene& scene,
                                    const DetectorSettings& settings, const BodyStream& stream) {
  nlohmann::json s = settings_json(r.common, scene);
  s["tracking"] = stream.source();
  s["format"] = stream.format();
  s["period_s"] = settings.period_s;
  s["samples"] = settings.samples;
  s["smooth_windows"] = settings.smooth_windows;
  add_scoring_json(s, settings.score, settings.threshold, settings.max_gap_s,
                   settings.position_noise_m);
  s["onset_s"] = optional_json(r.onset_s);
  if (r.swarm) {
    s["swarm"] = true;
    s["neighbours"] = to_string(r.neighbours);
  }
  return s;
}

/// The live page of a run (--serve), bound before its stream is opened; none without --serve.
std::unique_ptr<LiveServer> open_live_page(const FollowRun& r) {
  if (!r.follow.serve) return nullptr;
  auto server = std::make_unique<LiveServer>(parse_serve_address(*r.follow.serve));
  std::fprintf(stderr, "detect: the live page is at %s\n", server->url().c_str());
  return server;
}

/// Hands the live page its first record, which only the page gets (it is not among the JSON
/// Lines): the settings, the stream's bodies and the arena's radius, to draw it to scale.
void publish_live_settings(LiveServer* page, const FollowRun& r, const Scene& scene,
                           const DetectorSettings& settings, const BodyStream& stream) {
  if (page == nullptr) return;
  nlohmann::json s = follow_settings_json(r, scene, settings, stream);
  s["event"] = "settings";
  s["bodies"] = stream.bodies();
  s["arena_radius_m"] = scene.arena.radius_m;
  page->publish(s.dump());
}

/// The summary record of a live run.
nlohmann::json follow_summary(const FollowRun& r, const Scene& scene,
                              const DetectorSettings& settings, const BodyStream& stream,
                              const std::vector<LiveBodySummary>& summaries,
                              const FollowReport& report, bool signalled) {
  nlohmann::json s = follow_settings_json(r, scene, settings, stream);
  s["event"] = "summary";
  s["ended_by"] = signalled ? "signal" : "end of input";
  s["bad_lines"] = stream.problems().bad_lines;
  s["dropped_frames"] = stream.problems().dropped_frames;
  s["skipped_body_frames"] = stream.problems().skipped_bodies;
  s["bodies"] = nlohmann::json::array();
  for (std::size_t k = 0; k < summaries.size(); ++k) {
    s["bodies"].push_back(live_body_json(summaries[k], report.latency_s(k)));
  }
  return s;
}

void print_summary_text(const nlohmann::json& s, const BodyStream& stream, double wall_s) {
  for (const nlohmann::json& b : s["bodies"]) {
    std::printf(
        "%s: %d windows (%d skipped), %s%s\n", b["body"].get<std::string>().c_str(),
        b["windows"].get<int>(), b["windows_skipped"].get<int>(),
        b["fault"].get<bool>()
            ? ("fault detected at t = " + number_text(b["first_alarm_s"].get<double>()) + " s")
                  .c_str()
            : "no fault detected",
        b["lost"].get<bool>() ? " (lost at the end)" : "");
  }
  std::printf("stream ended by %s after %.1f s; %ld bad line(s), %ld dropped frame(s)\n",
              s["ended_by"].get<std::string>().c_str(), wall_s, stream.problems().bad_lines,
              stream.problems().dropped_frames);
  std::fflush(stdout);
}

/// The end of a live run started at `t0`: its summary record (or text), with each body's
/// `summaries` and the wall time.
void end_follow(const FollowRun& r, const Scene& scene, const DetectorSettings& settings,
                const InterruptibleStream& stream, const std::vector<LiveBodySummary>& summaries,
                const FollowReport& report, std::chrono::steady_clock::time_point t0) {
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json s =
      follow_summary(r, scene, settings, *stream, summaries, report, stream.signalled());
  s["wall_time_s"] = wall_s;
  if (report.records()) report.record(s);
  if (!r.common.json) print_summary_text(s, *stream, wall_s);
  report.say_what_was_not_served();
}

/// Each robot of a followed swarm at the end of the run.
std::vector<LiveBodySummary> swarm_summary(const LiveSwarmDetector& d,
                                           const std::vector<std::string>& bodies,
                                           const std::vector<bool>& lost) {
  std::vector<LiveBodySummary> out;
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    LiveBodySummary b;
    b.name = bodies[k];
    b.frames = d.frames(k);
    b.windows = d.windows();
    b.skipped_windows = d.skipped_windows(k);
    b.fault_windows = d.fault_windows(k);
    b.first_alarm_s = d.first_alarm_s(k);
    b.lost = lost[k];
    b.last_frame_s = d.last_frame_s(k);
    b.tracking_noise = d.tracking_noise(k);
    out.push_back(std::move(b));
  }
  return out;
}

/// detect --follow --swarm: the named bodies as one swarm; each window's records robot by robot
/// as the window closes, and robots lost and found as LiveMonitor reports them.
void run_swarm_follow(const FollowRun& r) {
  require_swarm_bodies(r.bodies);
  if (r.bodies[0] == "all") {
    throw InputError(
        "--body all: --follow --swarm needs its robots named (a live stream cannot tell a "
        "static body from a robot that has not moved yet)");
  }
  require_in_open_closed("lost_after_s", r.follow.lost_after_s, 0.0, kMaxLostAfterS, "s");
  const Scene scene = load_scene(r.common);
  warn_without_process_noise(scene);
  const DetectorSettings settings = follow_settings(r, scene);
  const auto simulator = make_simulator(scene);
  const std::unique_ptr<LiveServer> page = open_live_page(r);
  const InterruptibleStream stream(r, scene);
  if (stream->format() == "poses" && r.bodies.size() > 1) {
    throw InputError::in_file(stream->source(), "--swarm: a pose CSV holds one body, not the " +
                                                    std::to_string(r.bodies.size()) + " of --body");
  }
  LiveSwarmDetector detector(*simulator, settings, r.neighbours, r.bodies.size(), stream->source());
  const auto t0 = std::chrono::steady_clock::now();
  FollowReport report(*stream, settings, r.onset_s, r.common.json, page.get());
  report.header(scene);
  publish_live_settings(page.get(), r, scene, settings, *stream);
  // The stream's bodies are the named ones, in order (open_followed asks for them): robot k is
  // the stream's body k.
  std::vector<bool> lost(r.bodies.size(), false);
  std::vector<double> lost_at(r.bodies.size(), 0.0);
  LiveEvent e;
  SwarmStreamObserver observer;
  observer.on_read = [&] { e.read_at = std::chrono::steady_clock::now(); };
  observer.on_window = [&](const SwarmWindow& w) {
    e.kind = LiveEvent::Kind::window;
    e.body = w.robot;
    e.window = &w.window;
    e.stream_s = detector.clock_s();
    report.event(e);
  };
  observer.on_row = [&] {
    e.stream_s = stream->clock_s();
    e.window = nullptr;
    for (std::size_t k = 0; k < lost.size(); ++k) {
      e.body = k;
      if (lost[k] && detector.last_frame_s(k) > lost_at[k]) {
        lost[k] = false;
        e.kind = LiveEvent::Kind::found;
        e.last_frame_s = lost_at[k];
        report.event(e);
      }
      if (lost[k] || detector.frames(k) == 0) continue;
      if (!(e.stream_s - detector.last_frame_s(k) > r.follow.lost_after_s)) continue;
      lost[k] = true;
      lost_at[k] = detector.last_frame_s(k);
      e.kind = LiveEvent::Kind::lost;
      e.last_frame_s = lost_at[k];
      report.event(e);
    }
  };
  run_swarm_stream(detector, *stream, r.bodies, observer);
  end_follow(r, scene, settings, stream, swarm_summary(detector, r.bodies, lost), report, t0);
}

}  // namespace

void run_follow(const FollowRun& r) {
  require_in_open_closed("quiet_s", r.follow.quiet_s, 0.0, kMaxQuietS, "s");
  if (r.onset_s && !std::isfinite(*r.onset_s)) throw InputError("--onset: must be finite");
  if (r.follow.serve) parse_serve_address(*r.follow.serve);  // refused before the model
  if (r.swarm) {
    run_swarm_follow(r);
    return;
  }
  selection(r.bodies);  // refused before the model loads
  const Scene scene = load_scene(r.common);
  warn_without_process_noise(scene);
  const DetectorSettings settings = follow_settings(r, scene);
  const auto simulator = make_simulator(scene);
  LiveMonitor monitor(*simulator, settings, r.follow.lost_after_s);

  const std::unique_ptr<LiveServer> page = open_live_page(r);
  const InterruptibleStream stream(r, scene);

  const auto t0 = std::chrono::steady_clock::now();
  FollowReport report(*stream, settings, r.onset_s, r.common.json, page.get());
  report.header(scene);
  publish_live_settings(page.get(), r, scene, settings, *stream);
  monitor.run(*stream, [&](const LiveEvent& e) { report.event(e); });
  end_follow(r, scene, settings, stream, monitor.summary(*stream), report, t0);
}

}  // namespace foresight::cli
