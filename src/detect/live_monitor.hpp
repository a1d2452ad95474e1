#pragma once
/// \file Live detection of every rigid body in a stream: one LiveDetector a body (each with its
/// own windows, state and alarms, all from the same settings and seed, so each body's windows are
/// those detect() gives on its own recording), and bodies that stop being tracked reported as
/// lost, not as faulty.
#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "detect/live_detector.hpp"
#include "foresight/detect/detector.hpp"
#include "foresight/rollout/simulator.hpp"
#include "track/body_stream.hpp"

namespace foresight {

/// Something a live run reports as it happens.
struct LiveEvent {
  enum class Kind {
    window,  ///< a window closed (`window`)
    lost,    ///< the body sent no frame for the lost-after time of the stream's clock
    found,   ///< a lost body is tracked again
  };
  Kind kind = Kind::window;
  std::size_t body = 0;                     ///< index into the stream's bodies()
  const DetectionWindow* window = nullptr;  ///< Kind::window
  double stream_s = 0.0;                    ///< the stream's clock (BodyStream::clock_s)
  double last_frame_s = 0.0;                ///< the body's last frame (before it was found)
  /// When the data row that caused it was read (for the verdict's latency).
  std::chrono::steady_clock::time_point read_at;
};

/// One body at the end of a live run.
struct LiveBodySummary {
  std::string name;
  std::size_t frames = 0;
  int windows = 0;
  int skipped_windows = 0;
  int fault_windows = 0;
  std::optional<double> first_alarm_s;
  bool lost = false;  ///< lost at the end
  double last_frame_s = 0.0;
  TrackingNoise tracking_noise;
};

/// Longest lost-after time accepted: a day.
inline constexpr double kMaxLostAfterS = 86400.0;

class LiveMonitor {
 public:
  /// `simulator` must outlive the monitor. Throws FieldError for bad settings, and for a
  /// lost_after_s outside (0, kMaxLostAfterS].
  LiveMonitor(const Simulator& simulator, const DetectorSettings& settings, double lost_after_s);
  ~LiveMonitor();
  LiveMonitor(const LiveMonitor&) = delete;
  LiveMonitor& operator=(const LiveMonitor&) = delete;

  /// Reads `stream` to its end, reporting each window as it closes and each body lost or found.
  /// At the end, each body's last windows are closed as detect() closes them.
  void run(BodyStream& stream, const std::function<void(const LiveEvent&)>& on_event);

  /// Every body of `stream` (run's), in the order of its bodies().
  std::vector<LiveBodySummary> summary(const BodyStream& stream) const;

 private:
  struct Body {
    std::unique_ptr<LiveDetector> detector;
    bool lost = false;
  };
  Body& body(std::size_t index, const std::string& name);

  const Simulator& simulator_;
  DetectorSettings settings_;
  double lost_after_s_;
  std::vector<Body> bodies_;
};

}  // namespace foresight
