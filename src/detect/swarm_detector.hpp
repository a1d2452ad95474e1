#pragma once
/// \file The swarm detector of detector.hpp (detect_swarm) fed one tracked frame at a time, frames
/// of every robot of the swarm interleaved as a tracking stream gives them: `detect --swarm` (a
/// loop over it, on a recorded run) and `detect --follow --swarm` (on a live stream) give the
/// same windows, bit for bit, for the same frames in the same order.
///
/// When window i [t0, t1] is decided: each robot's pose at a time t is settled once the robot has
/// a frame after t (+ 1 us), or once the stream's clock (the latest frame of any robot) is past
/// t + max_gap_s (+ 1 us), after which no frame can bridge a gap over t. With replayed
/// neighbours the window's predictions start once every robot's pose at t1 is settled (they need
/// the neighbours' paths to t1), with simulated ones once every pose at t0 is (on a thread of
/// their own, while the window's frames come in); the window closes once every pose at t1 is
/// settled, or at the end of the input when t1 is not past the stream's last frame. Its
/// windows are appended to `closed` robot by robot, in the order of the bodies.
#include <cstddef>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "foresight/core/pose.hpp"
#include "foresight/detect/detector.hpp"
#include "foresight/predict/predictor.hpp"
#include "foresight/rollout/simulator.hpp"
#include "foresight/track/tracked_pose.hpp"
#include "foresight/track/tracking_noise.hpp"
#include "track/body_stream.hpp"

namespace foresight {

/// One robot's window, as the swarm detector closes it.
struct SwarmWindow {
  std::size_t robot = 0;  ///< index into the bodies
  DetectionWindow window;
};

class LiveSwarmDetector {
 public:
  /// A swarm of `robots` robots (>= 1). `simulator` must outlive the detector. Throws FieldError
  /// for bad settings (validate()) or no robot.
  LiveSwarmDetector(const Simulator& simulator, const DetectorSettings& settings,
                    NeighbourModel neighbours, std::size_t robots, std::string source);
  /// Waits for a prediction still running.
  ~LiveSwarmDetector();
  LiveSwarmDetector(const LiveSwarmDetector&) = delete;
  LiveSwarmDetector& operator=(const LiveSwarmDetector&) = delete;

  /// Why a frame at `t_s` would be refused (LiveDetector::refusal's rule, over the frames of all
  /// robots and the stream's clock); nothing when it is taken.
  std::optional<std::string> refusal(double t_s) const;
  /// Adds the next tracked frame of robot `robot` (after that robot's previous frame; robot
  /// centre pose). The windows it closes are appended to `closed`. Throws InputError (the
  /// source) for a frame not after the robot's previous one or one refusal() refuses, FieldError
  /// (start_s) as LiveDetector::add_frame does; either leaves the detector as it was.
  void add_frame(std::size_t robot, double t_s, const Pose2& pose,
                 std::vector<SwarmWindow>& closed);
  /// The input has ended: closes the windows its last frames allow, and forgets the one that
  /// runs past the end.
  void finish(std::vector<SwarmWindow>& closed);

  std::size_t robots() const { return tracks_.size(); }
  /// Frames added so far, of every robot, and of robot `robot`.
  std::size_t frames() const { return frames_; }
  std::size_t frames(std::size_t robot) const { return robot_frames_[robot]; }
  /// Time of robot `robot`'s last frame (0 before its first).
  double last_frame_s(std::size_t robot) const { return last_frame_s_[robot]; }
  /// The stream's clock: the latest frame of any robot (meaningful once frames() > 0).
  double clock_s() const { return clock_s_; }
  std::optional<double> start_s() const { return start_s_; }
  /// Robot `robot`'s first alarm so far, windows closed, and of them skipped and flagged.
  std::optional<double> first_alarm_s(std::size_t robot) const {
    return scorers_[robot].first_alarm_s();
  }
  int windows() const { return next_index_; }
  int skipped_windows(std::size_t robot) const { return skipped_[robot]; }
  int fault_windows(std::size_t robot) const { return faults_[robot]; }
  /// Robot `robot`'s tracking noise over its frames so far.
  TrackingNoise tracking_noise(std::size_t robot) const { return noise_[robot].estimate(); }
  double horizon_s() const { return horizon_s_; }
  std::int64_t control_steps() const { return control_steps_; }
  const DetectorSettings& settings() const { return settings_; }
  NeighbourModel neighbours() const { return neighbours_; }

 private:
  /// Whether every robot's pose at `t_s` is settled (see the file comment).
  bool settled(double t_s) const;
  /// Starts the current window's predictions when their inputs are settled (or at the end).
  void try_start(bool ended);
  /// Closes the current window when its end is settled (or at the end); returns whether it did.
  bool try_close(bool ended, std::vector<SwarmWindow>& closed);
  double t0_of(int index) const;
  double windows_up_to(double t_s) const;
  /// Launches the current window's predictions (the starts taken from the tracks).
  void launch();
  /// The predictions of the current window, robot by robot (replayed: robot j's own; simulated:
  /// the swarm's, for every robot whose start is known), or why none.
  struct WindowPredictions {
    std::vector<std::optional<Prediction>> replayed;  ///< replayed: robot j's, when made
    std::optional<Prediction> swarm;                  ///< simulated
  };
  WindowPredictions predict_window() const;

  const Simulator& simulator_;
  DetectorSettings settings_;
  NeighbourModel neighbours_;
  std::string source_;
  double horizon_s_ = 0.0;
  std::int64_t control_steps_ = 0;
  std::vector<RobotTrack> tracks_;  ///< each robot's frames from just before the time needed on
  std::vector<TrackingNoiseEstimator> noise_;
  std::vector<std::size_t> robot_frames_;
  std::vector<double> last_frame_s_;
  std::size_t frames_ = 0;
  double clock_s_ = 0.0;
  std::optional<double> start_s_;
  int next_index_ = 0;
  bool started_ = false;
  /// The current window, once started: each robot's start (or why it has none), why the model
  /// refuses its prediction's start (empty: it does not), its index in the swarm prediction
  /// (simulated; -1: not simulated), and the requests.
  std::vector<PoseAtTime> starts_;
  std::vector<std::string> refused_;
  std::vector<int> simulated_index_;
  std::vector<std::optional<PredictionRequest>> requests_;  ///< replayed: robot j's
  std::optional<PredictionRequest> swarm_request_;          ///< simulated
  std::future<WindowPredictions> predictions_;
  std::vector<WindowScorer> scorers_;
  std::vector<int> skipped_;
  std::vector<int> faults_;
};

/// What a caller may watch while a swarm detector reads a stream (each optional).
struct SwarmStreamObserver {
  /// Each data row, as soon as it is read (before its frames are added).
  std::function<void()> on_read;
  /// Every window of every robot, once scored.
  std::function<void(const SwarmWindow& window)> on_window;
  /// Each data row read, after its frames are added (the robots' frames in it).
  std::function<void()> on_row;
  /// Each frame the detector takes, once added: robot `robot`'s centre pose at `t_s`.
  std::function<void(std::size_t robot, double t_s, const Pose2& pose)> on_frame;
};

/// Throws FieldError (bodies) for no body, or one named twice: the robots a swarm detector
/// takes (detect_swarm checks them; a caller may before it opens their stream).
void check_swarm_bodies(const std::vector<std::string>& bodies);

/// Feeds `detector` the frames of `stream` to its end (the frames of robot j: those of the
/// stream's body named bodies[j]; other bodies' are left out), then finish(). A frame the
/// detector refuses is dropped (BodyStream::drop_frame: reported when live, else thrown).
void run_swarm_stream(LiveSwarmDetector& detector, BodyStream& stream,
                      const std::vector<std::string>& bodies, const SwarmStreamObserver& observer);

/// detect_swarm (detector.hpp) over a stream holding the bodies' frames: run_swarm_stream, then
/// the run of each robot. Throws as detect_swarm does, for a body without a frame in the stream
/// (InputError naming --body), and for a bad frame anywhere in the stream.
SwarmDetectionRun detect_swarm(const Simulator& simulator, BodyStream& stream,
                               const std::vector<std::string>& bodies,
                               const DetectorSettings& settings, NeighbourModel neighbours,
                               const SwarmStreamObserver& observer = {});

/// The span of a body's tracked positions (the diagonal of their bounding box, metres), body by
/// body of `stream` read to its end: what `--body all` tells a robot from a static rigid body
/// with (kStaticBodySpanM).
std::vector<double> body_spans(BodyStream& stream);

/// A body whose tracked positions span less than this over a run (body_spans) is static (an
/// arena marker set, a calibration square), not a robot: 5 cm. A robot of the recorded runs
/// crosses the arena; a static body's span is its tracking noise (well under 1 mm).
inline constexpr double kStaticBodySpanM = 0.05;

/// A body left out of a swarm's robots as static, and its span (m).
struct StaticBody {
  std::string name;
  double span_m = 0.0;
};

/// The robots of `stream` read to its end: its bodies whose span (body_spans) is at least
/// kStaticBodySpanM, in the stream's order; the others into `left_out` (when not null). Throws
/// InputError (the stream's source) when no body moves that far.
std::vector<std::string> moving_bodies(BodyStream& stream, std::vector<StaticBody>* left_out);

}  // namespace foresight
