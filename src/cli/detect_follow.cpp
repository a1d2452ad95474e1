// `foresight detect --follow` (see detect_follow.hpp).
#include "cli/detect_follow.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "foresight/core/checks.hpp"
#include "foresight/core/error.hpp"
#include "foresight/detect/alarms.hpp"
#include "foresight/detect/live_monitor.hpp"
#include "foresight/io/interrupt_cleanup.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "foresight/track/body_stream.hpp"
#include "foresight/track/floor_track.hpp"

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

std::string window_line(const std::string& body, const DetectionWindow& w) {
  char b[256];
  if (w.skipped) {
    std::snprintf(b, sizeof b, "%-12s %6d %8.2f %8.2f  skipped: ", body.c_str(), w.index, w.t0_s,
                  w.t1_s);
    return b + w.skip_reason;
  }
  std::snprintf(b, sizeof b, "%-12s %6d %8.2f %8.2f %11.4f %11.4f %11.2f %9.2g  %s", body.c_str(),
                w.index, w.t0_s, w.t1_s, w.distance_m, w.smoothed_m, w.mahalanobis, w.p_value,
                w.fault ? "FAULT" : "-");
  return b;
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
}

void run_follow(const FollowRun& r) {
  require_in_open_closed("quiet_s", r.follow.quiet_s, 0.0, kMaxQuietS, "s");
  if (r.onset_s && !std::isfinite(*r.onset_s)) throw InputError("--onset: must be finite");
  const std::vector<std::string> bodies = selection(r.bodies);
  const Scene scene = load_scene(r.common);
  warn_without_process_noise(scene);
  DetectorSettings settings =
      detector_settings(r.detector, r.common.seed, r.common.threads, scene.calibration);
  settings.start_s = r.start_s;
  settings.keep_endpoints = false;
  validate(settings);
  warn_about_threshold(r.detector, settings, scene.fidelity);
  const auto simulator = make_simulator(scene);
  LiveMonitor monitor(*simulator, settings, r.follow.lost_after_s);

  // The first SIGINT, SIGTERM or SIGHUP ends the input (and the run, with its summary).
  std::atomic<bool> stop{false};
  stop_on_interrupt(&stop);
  struct Unregister {
    ~Unregister() { stop_on_interrupt(nullptr); }
  } unregister;
  BodyStreamOptions options;
  options.bodies = bodies;
  options.up = parse_up_axis(r.detector.up);
  options.pivot = scene.calibration.tracking;
  options.follow = FollowInput{r.follow.quiet_s, &stop};
  options.live = true;
  options.on_problem = [](const std::string& m) {
    std::fprintf(stderr, "detect: %s\n", m.c_str());
  };
  const std::unique_ptr<BodyStream> stream = open_body_stream(r.tracking, options);

  const bool json = r.common.json;
  const auto t0 = std::chrono::steady_clock::now();
  if (!json) {
    std::printf(
        "%s (%s): windows of %.3g s, %d rollouts each (fidelity %s, seed %llu), %s >= %.4g\n",
        stream->source().c_str(), stream->format().c_str(), settings.period_s, settings.samples,
        scene.fidelity.name.c_str(), static_cast<unsigned long long>(settings.seed),
        to_string(settings.score).c_str(), settings.threshold);
    std::printf("%-12s %6s %8s %8s %11s %11s %11s %9s  %s\n", "body", "window", "t0_s", "t1_s",
                "distance_m", "smoothed_m", "mahalanobis", "p_value", "fault");
    std::fflush(stdout);
  }
  // Each body's alarms, counted as run_alarms counts a recorded run's.
  std::vector<AlarmTally> alarms;
  monitor.run(*stream, [&](const LiveEvent& e) {
    const std::string& name = stream->bodies()[e.body];
    if (e.kind != LiveEvent::Kind::window) {
      const bool lost = e.kind == LiveEvent::Kind::lost;
      std::fprintf(stderr,
                   "detect: body '%s' %s (its last frame at t = %.3f s; stream at %.3f s)\n",
                   name.c_str(), lost ? "lost" : "tracked again", e.last_frame_s, e.stream_s);
      if (json) {
        write_record(nlohmann::json{{"event", lost ? "lost" : "found"},
                                    {"body", name},
                                    {"last_frame_s", e.last_frame_s},
                                    {"stream_s", e.stream_s},
                                    {"decided_at_s", unix_time_s()}}
                         .dump());
      }
      return;
    }
    const DetectionWindow& w = *e.window;
    while (alarms.size() <= e.body) alarms.emplace_back(r.onset_s);
    alarms[e.body].add(w.t0_s, w.t1_s, w.skipped, w.fault);
    if (json) {
      nlohmann::json j = window_json(w, false);
      j["event"] = "window";
      j["body"] = name;
      j["decided_at_s"] = unix_time_s();
      // From reading the frame that closed the window to this record.
      j["verdict_latency_s"] =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - e.read_at).count();
      write_record(j.dump());
    } else {
      write_record(window_line(name, w));
    }
    if (w.skipped) {  // a gap in the tracking (or a start the model refuses)
      std::fprintf(stderr, "detect: body '%s', window %d (t = %.2f to %.2f s) skipped: %s\n",
                   name.c_str(), w.index, w.t0_s, w.t1_s, w.skip_reason.c_str());
    }
    if (w.fault) {
      std::fprintf(stderr,
                   "detect: ALARM: body '%s', window %d (t = %.2f to %.2f s): %s %.4g >= %.4g\n",
                   name.c_str(), w.index, w.t0_s, w.t1_s, to_string(settings.score).c_str(),
                   w.score, settings.threshold);
    }
  });
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::json s = settings_json(r.common, scene);
  s["event"] = "summary";
  s["tracking"] = stream->source();
  s["format"] = stream->format();
  s["period_s"] = settings.period_s;
  s["samples"] = settings.samples;
  s["smooth_windows"] = settings.smooth_windows;
  add_scoring_json(s, settings.score, settings.threshold, settings.max_gap_s,
                   settings.position_noise_m);
  s["ended_by"] = stop.load() ? "signal" : "end of input";
  s["bad_lines"] = stream->problems().bad_lines;
  s["dropped_frames"] = stream->problems().dropped_frames;
  s["skipped_body_frames"] = stream->problems().skipped_bodies;
  s["onset_s"] = optional_json(r.onset_s);
  s["bodies"] = nlohmann::json::array();
  const std::vector<LiveBodySummary> summaries = monitor.summary(*stream);
  for (std::size_t k = 0; k < summaries.size(); ++k) {
    const LiveBodySummary& b = summaries[k];
    nlohmann::json j{{"body", b.name},
                     {"frames", b.frames},
                     {"windows", b.windows},
                     {"windows_skipped", b.skipped_windows},
                     {"fault_windows", b.fault_windows},
                     {"first_alarm_s", optional_json(b.first_alarm_s)},
                     {"fault", b.first_alarm_s.has_value()},
                     {"lost", b.lost},
                     {"last_frame_s", b.frames > 0 ? nlohmann::json(b.last_frame_s) : nullptr},
                     {"tracking_noise",
                      {{"position_sd_m", b.tracking_noise.position_sd_m},
                       {"heading_sd_rad", b.tracking_noise.heading_sd_rad}}}};
    j["latency_s"] =
        optional_json(k < alarms.size() ? alarms[k].alarms().latency_s : std::optional<double>());
    s["bodies"].push_back(std::move(j));
  }
  s["wall_time_s"] = wall_s;
  if (json) {
    write_record(s.dump());
    return;
  }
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
              s["ended_by"].get<std::string>().c_str(), wall_s, stream->problems().bad_lines,
              stream->problems().dropped_frames);
  std::fflush(stdout);
}

}  // namespace foresight::cli
