// The swarm detector (see foresight/detect/detector.hpp detect_swarm, detect/swarm_detector.hpp).
#include "detect/swarm_detector.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "core/cancel.hpp"
#include "core/rng.hpp"
#include "detect/live_detector.hpp"
#include "foresight/core/error.hpp"
#include "foresight/core/robot_io.hpp"

namespace foresight {

std::string to_string(NeighbourModel model) {
  return model == NeighbourModel::simulated ? "simulated" : "replayed";
}

NeighbourModel parse_neighbour_model(const std::string& text) {
  for (const NeighbourModel m : {NeighbourModel::replayed, NeighbourModel::simulated})
    if (text == to_string(m)) return m;
  throw FieldError("neighbours", "must be replayed or simulated, got '" + text + "'");
}

std::uint64_t swarm_window_seed(std::uint64_t seed, int index, int robot) {
  Rng rng(seed, static_cast<std::uint64_t>(index) +
                    static_cast<std::uint64_t>(robot) * kRobotStreamStride);
  return rng.next();
}

ReplayedRobot replayed_path(const RobotTrack& track, double t0_s, std::int64_t control_steps,
                            double max_gap_s) {
  ReplayedRobot r;
  PoseAtTime at = pose_at(track, t0_s, max_gap_s);
  if (!at.available) {
    // Its last known pose: the last frame before t0 (pose_at counts one within 1 us as at t0).
    const auto after = std::lower_bound(track.t_s.begin(), track.t_s.end(), t0_s);
    if (after == track.t_s.begin()) return r;
    at.pose = track.pose[std::size_t(after - track.t_s.begin()) - 1];
  }
  r.poses.reserve(std::size_t(control_steps) + 1);
  r.poses.push_back(at.pose);
  for (std::int64_t k = 1; k <= control_steps; ++k) {
    const PoseAtTime p = pose_at(track, t0_s + double(k) * kControlPeriodS, max_gap_s);
    r.poses.push_back(p.available ? p.pose : r.poses.back());
  }
  return r;
}

LiveSwarmDetector::LiveSwarmDetector(const Simulator& simulator, const DetectorSettings& settings,
                                     NeighbourModel neighbours, std::size_t robots,
                                     std::string source)
    : simulator_(simulator),
      settings_(settings),
      neighbours_(neighbours),
      source_(std::move(source)),
      tracks_(robots),
      noise_(robots),
      robot_frames_(robots, 0),
      last_frame_s_(robots, 0.0),
      scorers_(robots, WindowScorer(settings.smooth_windows, settings.score, settings.threshold)),
      skipped_(robots, 0),
      faults_(robots, 0) {
  validate(settings_);
  if (robots == 0) throw FieldError("bodies", "a swarm needs at least one robot");
  control_steps_ = std::llround(settings_.period_s / kControlPeriodS);
  horizon_s_ = double(control_steps_) * kControlPeriodS;
  for (RobotTrack& t : tracks_) t.source = source_;
  start_s_ = settings_.start_s;
}

LiveSwarmDetector::~LiveSwarmDetector() {
  if (predictions_.valid()) predictions_.wait();
}

double LiveSwarmDetector::t0_of(int index) const {
  return *start_s_ + double(index) * settings_.period_s;
}

double LiveSwarmDetector::windows_up_to(double t_s) const {
  const double start = start_s_ ? *start_s_ : t_s;
  return std::max(0.0, (t_s - start) / settings_.period_s);
}

std::optional<std::string> LiveSwarmDetector::refusal(double t_s) const {
  if (frames_ == 0) return std::nullopt;
  return frame_refusal(t_s, windows_up_to(t_s), frames_, *start_s_, clock_s_);
}

void LiveSwarmDetector::add_frame(std::size_t robot, double t_s, const Pose2& pose,
                                  std::vector<SwarmWindow>& closed) {
  if (robot_frames_[robot] > 0 && !(t_s > last_frame_s_[robot])) {
    throw InputError::in_file(
        source_, "frame at t = " + number_text(t_s) + " s is not after the robot's previous one");
  }
  if (frames_ == 0 && windows_up_to(t_s) > double(LiveDetector::max_windows(1))) {
    throw FieldError("start_s", "is " + number_text(std::floor(windows_up_to(t_s))) +
                                    " windows before the first frame (t = " + number_text(t_s) +
                                    " s), more than the " +
                                    std::to_string(LiveDetector::max_windows(1)) +
                                    " a run may start with");
  }
  if (const std::optional<std::string> why = refusal(t_s)) throw InputError::in_file(source_, *why);
  RobotTrack& track = tracks_[robot];
  track.t_s.push_back(t_s);
  track.pose.push_back(pose);
  noise_[robot].add(t_s, pose);
  ++robot_frames_[robot];
  last_frame_s_[robot] = t_s;
  clock_s_ = frames_ == 0 ? t_s : std::max(clock_s_, t_s);
  ++frames_;
  if (!start_s_) start_s_ = t_s;
  if (frames_ < 2) return;  // as LiveDetector: windows start once the run has two frames
  advance_windows([&] { try_start(false); }, [&] { return try_close(false, closed); });
  if (track.size() > kPruneAbove) {
    // Needed: the frames from the current window's start (its replayed paths, and the last known
    // pose before it), or once its simulated prediction has started, from its end.
    const double t0 = t0_of(next_index_);
    const bool past_start = started_ && neighbours_ == NeighbourModel::simulated;
    drop_frames_before(track, past_start ? t0 + settings_.period_s : t0);
  }
}

void LiveSwarmDetector::finish(std::vector<SwarmWindow>& closed) {
  if (frames_ < 2) return;
  advance_windows([&] { try_start(true); }, [&] { return try_close(true, closed); });
  if (predictions_.valid()) predictions_.wait();
}

bool LiveSwarmDetector::settled(double t_s) const {
  if (clock_s_ > t_s + settings_.max_gap_s + kEndToleranceS) return true;
  for (std::size_t j = 0; j < tracks_.size(); ++j)
    if (robot_frames_[j] == 0 || !(last_frame_s_[j] > t_s + kEndToleranceS)) return false;
  return true;
}

void LiveSwarmDetector::try_start(bool ended) {
  if (started_) return;
  const double t0 = t0_of(next_index_);
  const double t1 = t0 + settings_.period_s;
  if (ended) {
    if (t1 > clock_s_ + kEndToleranceS) return;
  } else if (!settled(neighbours_ == NeighbourModel::replayed ? t1 : t0)) {
    return;
  }
  started_ = true;
  launch();
}

void LiveSwarmDetector::launch() {
  const std::size_t n = tracks_.size();
  const double t0 = t0_of(next_index_);
  starts_.assign(n, PoseAtTime{});
  refused_.assign(n, std::string());
  simulated_index_.assign(n, -1);
  requests_.assign(n, std::nullopt);
  swarm_request_.reset();
  for (std::size_t j = 0; j < n; ++j) starts_[j] = pose_at(tracks_[j], t0, settings_.max_gap_s);
  PredictionRequest base{Pose2{}, settings_.period_s, settings_.samples, 0, settings_.threads};
  base.start_position_sd_m = settings_.start_position_sd_m;
  base.start_heading_sd_rad = settings_.start_heading_sd_rad;
  base.start_moving = true;  // tracked during a run: already driving
  base.cancel = settings_.cancel;
  // The model's refusal of a start, in the words of LiveDetector for a robot alone.
  const auto refusal_of = [&](const PredictionRequest& r) -> std::string {
    try {
      if (r.swarm()) {
        simulator_.check_swarm_start(r.swarm_start());
      } else {
        simulator_.check_start(r.start);
      }
    } catch (const InputError& e) {
      return std::string(r.swarm() ? "the model refuses the swarm start: "
                                   : "the model refuses the start pose: ") +
             e.what();
    }
    return "";
  };
  if (neighbours_ == NeighbourModel::replayed) {
    // Each robot's path through the window once: every other robot's prediction replays it.
    std::vector<ReplayedRobot> paths(n);
    for (std::size_t k = 0; k < n; ++k)
      paths[k] = replayed_path(tracks_[k], t0, control_steps_, settings_.max_gap_s);
    for (std::size_t j = 0; j < n; ++j) {
      if (!starts_[j].available) continue;
      PredictionRequest r = base;
      r.start = starts_[j].pose;
      r.seed = swarm_window_seed(settings_.seed, next_index_, int(j));
      for (std::size_t k = 0; k < n; ++k)
        if (k != j && !paths[k].poses.empty()) r.replayed.push_back(paths[k]);
      refused_[j] = refusal_of(r);
      if (refused_[j].empty()) requests_[j] = std::move(r);
    }
  } else {
    PredictionRequest r = base;
    r.seed = window_seed(settings_.seed, next_index_);
    int simulated = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (starts_[j].available) {
        (simulated == 0 ? r.start : r.others.emplace_back()) = starts_[j].pose;
        simulated_index_[j] = simulated++;
      } else {
        // Lost at t0: held at its last known pose, if it has one.
        ReplayedRobot held = replayed_path(tracks_[j], t0, 0, settings_.max_gap_s);
        if (!held.poses.empty()) r.replayed.push_back(std::move(held));
      }
    }
    if (simulated > 0) {
      const std::string why = refusal_of(r);
      for (std::size_t j = 0; j < n; ++j)
        if (simulated_index_[j] >= 0) refused_[j] = why;
      if (why.empty()) swarm_request_ = std::move(r);
    }
  }
  predictions_ = std::async(std::launch::async, [this] { return predict_window(); });
}

LiveSwarmDetector::WindowPredictions LiveSwarmDetector::predict_window() const {
  // Runs on its own thread while the detector takes frames: reads only the requests, which
  // stay as they are until the window closes (try_close waits for this first).
  WindowPredictions out;
  out.replayed.resize(requests_.size());
  for (std::size_t j = 0; j < requests_.size(); ++j)
    if (requests_[j]) out.replayed[j] = predict(simulator_, *requests_[j]);
  if (swarm_request_) out.swarm = predict(simulator_, *swarm_request_);
  return out;
}

bool LiveSwarmDetector::try_close(bool ended, std::vector<SwarmWindow>& closed) {
  if (!started_) return false;
  const double t0 = t0_of(next_index_);
  const double t1 = t0 + settings_.period_s;
  if (ended ? t1 > clock_s_ + kEndToleranceS : !settled(t1)) return false;
  WindowPredictions predictions = predictions_.get();
  for (std::size_t j = 0; j < tracks_.size(); ++j) {
    DetectionWindow w;
    w.index = next_index_;
    w.t0_s = t0;
    w.t1_s = t1;
    w.seed = swarm_window_seed(settings_.seed, next_index_, int(j));
    const PoseAtTime end = pose_at(tracks_[j], t1, settings_.max_gap_s);
    if (!starts_[j].available) {
      w.skipped = true;
      w.skip_reason = "lost: no pose at t0 = " + number_text(t0) + " s: " + starts_[j].reason;
    } else if (!end.available) {
      w.skipped = true;
      w.skip_reason = "lost: no pose at t1 = " + number_text(t1) + " s: " + end.reason;
    } else if (!refused_[j].empty()) {
      w.skipped = true;
      w.skip_reason = refused_[j];
    }
    if (starts_[j].available && end.available) w.start = starts_[j].pose;
    if (!w.skipped) {
      w.observed = end.pose;
      if (neighbours_ == NeighbourModel::replayed) {
        score_prediction(std::move(*predictions.replayed[j]), settings_.position_noise_m, w);
      } else {
        const int k = simulated_index_[j];
        Prediction& p = *predictions.swarm;
        score_prediction(k == 0 ? static_cast<PoseDistribution&&>(p) : std::move(p.others[k - 1]),
                         settings_.position_noise_m, w);
      }
      if (!settings_.keep_endpoints) w.endpoints = std::vector<Pose2>();
    }
    scorers_[j].score(w);
    skipped_[j] += w.skipped ? 1 : 0;
    faults_[j] += w.fault ? 1 : 0;
    closed.push_back(SwarmWindow{j, std::move(w)});
  }
  ++next_index_;
  started_ = false;
  return true;
}

namespace {

/// The run of `detector`, which has read the whole input, with the windows it closed; throws
/// InputError (the source) for a run too short or with no window evaluated.
SwarmDetectionRun swarm_run(const LiveSwarmDetector& detector, std::vector<SwarmWindow> windows,
                            const std::vector<std::string>& bodies, const std::string& source) {
  if (detector.frames() < 2)
    throw InputError::in_file(source, "the run holds fewer than two frames");
  SwarmDetectionRun run;
  run.source = source;
  run.settings = detector.settings();
  run.settings.cancel = nullptr;  // the caller's flag, not part of the result
  run.neighbours = detector.neighbours();
  run.horizon_s = detector.horizon_s();
  run.bodies = bodies;
  run.robots.resize(bodies.size());
  for (std::size_t j = 0; j < bodies.size(); ++j) {
    DetectionRun& r = run.robots[j];
    r.source = source;
    r.settings = run.settings;
    r.horizon_s = run.horizon_s;
    r.first_alarm_s = detector.first_alarm_s(j);
    r.tracking_noise = detector.tracking_noise(j);
  }
  bool evaluated = false;
  for (SwarmWindow& w : windows) {
    evaluated = evaluated || !w.window.skipped;
    run.robots[w.robot].windows.push_back(std::move(w.window));
  }
  if (run.robots[0].windows.empty()) {
    throw InputError::in_file(source, "the run (tracked from " + number_text(*detector.start_s()) +
                                          " to " + number_text(detector.clock_s()) +
                                          " s) is shorter than one " +
                                          number_text(run.settings.period_s) + " s period");
  }
  if (!evaluated) {
    throw InputError::in_file(
        source, "no window of any robot could be evaluated (all " + std::to_string(windows.size()) +
                    " skipped; the first: " + run.robots[0].windows.front().skip_reason + ")");
  }
  return run;
}

}  // namespace

void check_swarm_bodies(const std::vector<std::string>& bodies) {
  if (bodies.empty()) throw FieldError("bodies", "a swarm needs at least one robot");
  for (std::size_t i = 0; i < bodies.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (bodies[i] == bodies[k]) throw FieldError("bodies", "'" + bodies[i] + "' is named twice");
}

void run_swarm_stream(LiveSwarmDetector& detector, BodyStream& stream,
                      const std::vector<std::string>& bodies, const SwarmStreamObserver& observer) {
  std::vector<BodyFrame> frames;
  std::vector<SwarmWindow> closed;
  std::vector<int> robot_of;  // stream body index -> robot (-1: not a robot of the swarm)
  const auto report = [&] {
    if (observer.on_window)
      for (const SwarmWindow& w : closed) observer.on_window(w);
    closed.clear();
  };
  while (stream.next(frames)) {
    throw_if_cancelled(detector.settings().cancel);
    if (observer.on_read) observer.on_read();
    for (const BodyFrame& f : frames) {
      while (robot_of.size() < stream.bodies().size()) {
        const std::string& name = stream.bodies()[robot_of.size()];
        const auto it = std::find(bodies.begin(), bodies.end(), name);
        robot_of.push_back(it == bodies.end() ? -1 : int(it - bodies.begin()));
      }
      const int robot = robot_of[f.body];
      if (robot < 0) continue;
      if (const std::optional<std::string> why = detector.refusal(f.t_s)) {
        stream.drop_frame(f, *why);  // a frame far beyond the rest: as a bad line, skipped
        continue;
      }
      detector.add_frame(std::size_t(robot), f.t_s, f.pose, closed);
      if (observer.on_frame) observer.on_frame(std::size_t(robot), f.t_s, f.pose);
      report();
    }
    if (observer.on_row) observer.on_row();
  }
  detector.finish(closed);
  report();
}

SwarmDetectionRun detect_swarm(const Simulator& simulator, BodyStream& stream,
                               const std::vector<std::string>& bodies,
                               const DetectorSettings& settings, NeighbourModel neighbours,
                               const SwarmStreamObserver& observer) {
  check_swarm_bodies(bodies);
  LiveSwarmDetector detector(simulator, settings, neighbours, bodies.size(), stream.source());
  std::vector<SwarmWindow> windows;
  SwarmStreamObserver keep = observer;
  keep.on_window = [&](const SwarmWindow& w) {
    windows.push_back(w);
    if (observer.on_window) observer.on_window(windows.back());
  };
  run_swarm_stream(detector, stream, bodies, keep);
  for (std::size_t j = 0; j < bodies.size(); ++j)
    if (detector.frames(j) == 0)
      throw InputError::in_file(stream.source(),
                                "--body: '" + bodies[j] + "' has no tracked frame");
  return swarm_run(detector, std::move(windows), bodies, stream.source());
}

SwarmDetectionRun detect_swarm(const Simulator& simulator, const std::vector<RobotTrack>& tracks,
                               const std::vector<std::string>& bodies,
                               const DetectorSettings& settings, NeighbourModel neighbours) {
  check_swarm_bodies(bodies);
  if (tracks.size() != bodies.size()) {
    throw FieldError("tracks", std::to_string(tracks.size()) + " tracks for " +
                                   std::to_string(bodies.size()) + " bodies");
  }
  const std::string source = tracks[0].source;
  LiveSwarmDetector detector(simulator, settings, neighbours, bodies.size(), source);
  std::vector<SwarmWindow> windows;
  // The frames in time order, robots in order at one time (as a stream's rows give them).
  std::vector<std::size_t> next(tracks.size(), 0);
  for (;;) {
    throw_if_cancelled(settings.cancel);
    std::size_t robot = tracks.size();
    for (std::size_t j = 0; j < tracks.size(); ++j) {
      if (next[j] >= tracks[j].size()) continue;
      if (robot == tracks.size() || tracks[j].t_s[next[j]] < tracks[robot].t_s[next[robot]])
        robot = j;
    }
    if (robot == tracks.size()) break;
    const std::size_t i = next[robot]++;
    detector.add_frame(robot, tracks[robot].t_s[i], tracks[robot].pose[i], windows);
  }
  detector.finish(windows);
  for (std::size_t j = 0; j < bodies.size(); ++j)
    if (tracks[j].size() == 0)
      throw InputError::in_file(source, "body '" + bodies[j] + "' has no tracked frame");
  return swarm_run(detector, std::move(windows), bodies, source);
}

std::vector<double> body_spans(BodyStream& stream) {
  struct Box {
    double x0 = 0.0, x1 = 0.0, y0 = 0.0, y1 = 0.0;
    bool seen = false;
  };
  std::vector<Box> boxes;
  std::vector<BodyFrame> frames;
  while (stream.next(frames)) {
    for (const BodyFrame& f : frames) {
      if (boxes.size() <= f.body) boxes.resize(f.body + 1);
      Box& b = boxes[f.body];
      const double x = f.pose.x_m, y = f.pose.y_m;
      if (!b.seen) b = Box{x, x, y, y, true};
      b.x0 = std::min(b.x0, x);
      b.x1 = std::max(b.x1, x);
      b.y0 = std::min(b.y0, y);
      b.y1 = std::max(b.y1, y);
    }
  }
  std::vector<double> spans(stream.bodies().size(), 0.0);
  for (std::size_t i = 0; i < boxes.size() && i < spans.size(); ++i)
    spans[i] = std::hypot(boxes[i].x1 - boxes[i].x0, boxes[i].y1 - boxes[i].y0);
  return spans;
}

std::vector<std::string> moving_bodies(BodyStream& stream, std::vector<StaticBody>* left_out) {
  const std::vector<double> spans = body_spans(stream);
  std::vector<std::string> robots;
  for (std::size_t i = 0; i < spans.size(); ++i) {
    if (spans[i] >= kStaticBodySpanM)
      robots.push_back(stream.bodies()[i]);
    else if (left_out != nullptr)
      left_out->push_back({stream.bodies()[i], spans[i]});
  }
  if (robots.empty())
    throw InputError::in_file(stream.source(), "no body moves " +
                                                   std::to_string(int(kStaticBodySpanM * 1e3)) +
                                                   " mm or more: none is a robot");
  return robots;
}

}  // namespace foresight
