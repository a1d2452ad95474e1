// Live detection of every body in a stream (see foresight/detect/live_monitor.hpp).
#include "foresight/detect/live_monitor.hpp"

#include <optional>
#include <string>

#include "foresight/core/checks.hpp"

namespace foresight {

LiveMonitor::LiveMonitor(const Simulator& simulator, const DetectorSettings& settings,
                         double lost_after_s)
    : simulator_(simulator), settings_(settings), lost_after_s_(lost_after_s) {
  validate(settings_);
  require_in_open_closed("lost_after_s", lost_after_s, 0.0, kMaxLostAfterS, "s");
}

LiveMonitor::~LiveMonitor() = default;

LiveMonitor::Body& LiveMonitor::body(std::size_t index, const std::string& name) {
  if (bodies_.size() <= index) bodies_.resize(index + 1);
  Body& b = bodies_[index];
  if (!b.detector) b.detector = std::make_unique<LiveDetector>(simulator_, settings_, name);
  return b;
}

void LiveMonitor::run(BodyStream& stream, const std::function<void(const LiveEvent&)>& on_event) {
  std::vector<BodyFrame> frames;
  std::vector<DetectionWindow> closed;
  LiveEvent e;
  const auto report_windows = [&](std::size_t b) {
    for (const DetectionWindow& w : closed) {
      e.kind = LiveEvent::Kind::window;
      e.body = b;
      e.window = &w;
      on_event(e);
    }
    closed.clear();
  };
  while (stream.next(frames)) {
    e.read_at = std::chrono::steady_clock::now();
    e.stream_s = stream.clock_s();
    for (const BodyFrame& f : frames) {
      Body& b = body(f.body, stream.bodies()[f.body]);
      if (const std::optional<std::string> why = b.detector->refusal(f.t_s)) {
        stream.drop_frame(f, *why);  // a frame far beyond the rest: as a bad line, skipped
        continue;
      }
      if (b.lost) {
        b.lost = false;
        e.kind = LiveEvent::Kind::found;
        e.body = f.body;
        e.window = nullptr;
        e.last_frame_s = b.detector->last_frame_s();
        on_event(e);
      }
      b.detector->add_frame(f.t_s, f.pose, closed);
      report_windows(f.body);
    }
    e.stream_s = stream.clock_s();  // without the frames dropped
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      Body& b = bodies_[i];
      if (!b.detector || b.lost || b.detector->frames() == 0) continue;
      if (!(e.stream_s - b.detector->last_frame_s() > lost_after_s_)) continue;
      b.lost = true;
      e.kind = LiveEvent::Kind::lost;
      e.body = i;
      e.window = nullptr;
      e.last_frame_s = b.detector->last_frame_s();
      on_event(e);
    }
  }
  e.read_at = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    if (!bodies_[i].detector) continue;
    bodies_[i].detector->finish(closed);
    report_windows(i);
  }
}

std::vector<LiveBodySummary> LiveMonitor::summary(const BodyStream& stream) const {
  std::vector<LiveBodySummary> out;
  for (std::size_t i = 0; i < stream.bodies().size(); ++i) {
    LiveBodySummary s;
    s.name = stream.bodies()[i];
    if (i < bodies_.size() && bodies_[i].detector) {
      const LiveDetector& d = *bodies_[i].detector;
      s.frames = d.frames();
      s.windows = d.windows();
      s.skipped_windows = d.skipped_windows();
      s.fault_windows = d.fault_windows();
      s.first_alarm_s = d.first_alarm_s();
      s.lost = bodies_[i].lost;
      s.last_frame_s = d.last_frame_s();
      s.tracking_noise = d.tracking_noise();
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace foresight
