// Swarm detection (detector.hpp detect_swarm, detect/swarm_detector.hpp): replayed neighbours
// follow their tracks exactly, a swarm of one gives the windows of detect(), a robot lost by the
// tracker is reported lost while the others go on with it held where it was last seen, and the
// same frames give the same windows however they are fed. The simulator here runs each robot
// alone (it accepts a swarm and records what it is given), so these tests hold whatever the
// simulators do with a swarm; the command's tests run the real ones.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "detect/swarm_detector.hpp"
#include "detect/window_fields.hpp"
#include "foresight/core/robot_io.hpp"
#include "foresight/detect/detector.hpp"
#include "foresight/model/scene.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {
// Its own names: the test files are compiled together (unity build).
namespace swarm_detection_test {

bool same_bits(const Pose2& a, const Pose2& b) {
  return std::memcmp(&a.x_m, &b.x_m, sizeof(double)) == 0 &&
         std::memcmp(&a.y_m, &b.y_m, sizeof(double)) == 0 &&
         std::memcmp(&a.theta_rad, &b.theta_rad, sizeof(double)) == 0;
}

/// The bits of a start pose, as a key.
std::string key_of(const Pose2& p) {
  std::string k(3 * sizeof(double), '\0');
  std::memcpy(&k[0], &p.x_m, sizeof(double));
  std::memcpy(&k[sizeof(double)], &p.y_m, sizeof(double));
  std::memcpy(&k[2 * sizeof(double)], &p.theta_rad, sizeof(double));
  return k;
}

/// Runs every simulated robot of a swarm alone (robot j on streams s + j kRobotStreamStride, as
/// SwarmStart says), and records the replayed robots of each swarm start it is given, by the
/// start pose of its first robot.
class IndependentRobots final : public Simulator {
 public:
  explicit IndependentRobots(const Simulator& inner) : inner_(inner) {}
  Pose2 rollout(const StartPose& from, std::int64_t steps, std::uint64_t seed, std::uint64_t stream,
                std::vector<TraceRow>* trace) const override {
    return inner_.rollout(from, steps, seed, stream, trace);
  }
  void check_start(const Pose2& pose) const override { inner_.check_start(pose); }
  void swarm_rollout(const SwarmStart& start, std::int64_t steps, std::uint64_t seed,
                     std::uint64_t stream, Pose2* out,
                     std::vector<std::vector<TraceRow>>* traces) const override {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      seen_.emplace(key_of(start.robots[0].pose), start);
    }
    if (traces != nullptr) traces->assign(start.robots.size(), {});
    for (std::size_t j = 0; j < start.robots.size(); ++j)
      out[j] = inner_.rollout(start.robots[j], steps, seed, stream + j * kRobotStreamStride,
                              traces != nullptr ? &(*traces)[j] : nullptr);
  }
  void check_swarm_start(const SwarmStart& start) const override {
    for (const StartPose& r : start.robots) inner_.check_start(r.pose);
  }
  /// The swarm start whose first robot started at `pose` (null when none did).
  const SwarmStart* seen(const Pose2& pose) const {
    const auto it = seen_.find(key_of(pose));
    return it == seen_.end() ? nullptr : &it->second;
  }

 private:
  const Simulator& inner_;
  mutable std::mutex mutex_;
  mutable std::map<std::string, SwarmStart> seen_;
};

DetectorSettings small_settings() {
  DetectorSettings s;
  s.period_s = 5.0;
  s.samples = 8;
  s.threads = 2;
  s.seed = 7;
  return s;
}

/// Three robots' healthy runs of 26 s on one clock: the model's own, each from its stream, robot
/// k's turned by k 120 degrees about the arena's centre (so that no two start alike).
std::vector<RobotTrack> three_tracks(const Scene& scene) {
  std::vector<RobotTrack> tracks;
  for (std::uint64_t k = 0; k < 3; ++k) {
    RobotTrack t = test::simulated_track(scene, 26.0, 0.0, 40 + k);
    const double a = 2.0943951023931953 * double(k), c = std::cos(a), sn = std::sin(a);
    for (Pose2& p : t.pose)
      p = Pose2{c * p.x_m - sn * p.y_m, sn * p.x_m + c * p.y_m,
                std::remainder(p.theta_rad + a, 2.0 * M_PI)};
    tracks.push_back(std::move(t));
  }
  return tracks;
}

/// The frames of each of `bodies` in the stream at `path`, as tracks.
std::vector<RobotTrack> read_tracks(const std::string& path, const std::vector<std::string>& bodies,
                                    const TrackingCalibration& pivot) {
  BodyStreamOptions o;
  o.bodies = bodies;
  o.pivot = pivot;
  const auto stream = open_body_stream(path, o);
  std::vector<RobotTrack> tracks(bodies.size());
  std::vector<BodyFrame> frames;
  while (stream->next(frames)) {
    for (const BodyFrame& f : frames) {
      tracks[f.body].source = path;
      tracks[f.body].t_s.push_back(f.t_s);
      tracks[f.body].pose.push_back(f.pose);
    }
  }
  return tracks;
}

const std::vector<std::string> kBodies{"epuck1", "epuck2", "epuck3"};

/// Every field window_fields() describes (the seed's exact bits too), and the endpoints.
void expect_same_window(const DetectionWindow& a, const DetectionWindow& b, bool reasons = true) {
  for (const WindowField& f : window_fields()) {
    if (f.type == WindowFieldType::text) {
      if (reasons) EXPECT_EQ(text_value(f, a), text_value(f, b)) << f.name;
    } else if (f.type == WindowFieldType::unsigned_integer) {
      EXPECT_EQ(unsigned_value(f, a), unsigned_value(f, b)) << f.name;
    } else {
      const double x = f.value(a), y = f.value(b);
      EXPECT_EQ(std::memcmp(&x, &y, sizeof x), 0) << f.name << " window " << a.index;
    }
  }
  ASSERT_EQ(a.endpoints.size(), b.endpoints.size());
  for (std::size_t i = 0; i < a.endpoints.size(); ++i)
    EXPECT_TRUE(same_bits(a.endpoints[i], b.endpoints[i]));
}

TEST(SwarmDetection, ReplayedPathsAreTheTracksInterpolatedPosesHeldThroughGaps) {
  const Scene scene = load_scene(SceneFiles{});
  RobotTrack track = test::simulated_track(scene, 12.0, 0.0, 5);
  // Frames every 30 ms (interpolated between), and a gap of 1 s from 6 s (longer than the gap
  // bridged: held).
  RobotTrack sparse;
  for (std::size_t i = 0; i < track.size(); i += 3) {
    if (track.t_s[i] > 6.0 && track.t_s[i] < 7.0) continue;
    sparse.t_s.push_back(track.t_s[i]);
    sparse.pose.push_back(track.pose[i]);
  }
  const double max_gap_s = 0.2, t0 = 3.005;
  const std::int64_t steps = 500;
  const ReplayedRobot r = replayed_path(sparse, t0, steps, max_gap_s);
  ASSERT_EQ(r.poses.size(), std::size_t(steps) + 1);
  int held = 0;
  for (std::int64_t k = 0; k <= steps; ++k) {
    const PoseAtTime p = pose_at(sparse, t0 + double(k) * kControlPeriodS, max_gap_s);
    if (p.available) {
      EXPECT_TRUE(same_bits(r.poses[std::size_t(k)], p.pose)) << "step " << k;
    } else {
      ++held;
      EXPECT_TRUE(same_bits(r.poses[std::size_t(k)], r.poses[std::size_t(k) - 1])) << k;
    }
  }
  EXPECT_GT(held, 90);  // the gap's steps
  // Lost at t0: held at its last frame before it; nothing known before the first frame.
  const ReplayedRobot lost = replayed_path(sparse, 6.5, 10, max_gap_s);
  ASSERT_EQ(lost.poses.size(), 11u);
  std::size_t before = 0;
  while (sparse.t_s[before + 1] < 6.5) ++before;
  EXPECT_TRUE(same_bits(lost.poses[0], sparse.pose[before]));
  EXPECT_TRUE(replayed_path(sparse, sparse.t_s[0] - 1.0, 10, max_gap_s).poses.empty());
}

TEST(SwarmDetection, EachRobotsPredictionReplaysTheOthersAlongTheirTracks) {
  const Scene scene = load_scene(SceneFiles{});
  const auto inner = make_simulator(scene);
  const IndependentRobots sim(*inner);
  const std::vector<RobotTrack> tracks = three_tracks(scene);
  const DetectorSettings s = small_settings();
  const SwarmDetectionRun run = detect_swarm(sim, tracks, kBodies, s, NeighbourModel::replayed);
  ASSERT_EQ(run.robots.size(), 3u);
  ASSERT_EQ(run.bodies, kBodies);
  const std::int64_t steps = 500;
  for (std::size_t j = 0; j < 3; ++j) {
    ASSERT_EQ(run.robots[j].windows.size(), 5u);
    for (const DetectionWindow& w : run.robots[j].windows) {
      ASSERT_FALSE(w.skipped) << w.skip_reason;
      EXPECT_EQ(w.seed, swarm_window_seed(s.seed, w.index, int(j)));
      const SwarmStart* start = sim.seen(w.start);
      ASSERT_NE(start, nullptr) << "robot " << j << " window " << w.index;
      ASSERT_EQ(start->robots.size(), 1u);
      ASSERT_EQ(start->replayed.size(), 2u);
      std::size_t r = 0;
      for (std::size_t k = 0; k < 3; ++k) {
        if (k == j) continue;
        const ReplayedRobot expected = replayed_path(tracks[k], w.t0_s, steps, s.max_gap_s);
        const std::vector<Pose2>& got = start->replayed[r++].poses;
        ASSERT_EQ(got.size(), expected.poses.size());
        for (std::size_t i = 0; i < got.size(); ++i) {
          ASSERT_TRUE(same_bits(got[i], expected.poses[i])) << "robot " << k << " step " << i;
          const PoseAtTime at = pose_at(tracks[k], w.t0_s + double(i) * kControlPeriodS, 0.2);
          ASSERT_TRUE(at.available);
          ASSERT_TRUE(same_bits(got[i], at.pose));
        }
      }
    }
  }
}

TEST(SwarmDetection, ASwarmOfOneGivesTheWindowsOfDetect) {
  const Scene scene = load_scene(SceneFiles{});
  const auto sim = make_simulator(scene);
  const RobotTrack track = test::simulated_track(scene, 20.0, 12.0, 9);
  const DetectorSettings s = small_settings();
  const DetectionRun alone = detect(*sim, track, s);
  for (const NeighbourModel m : {NeighbourModel::replayed, NeighbourModel::simulated}) {
    const SwarmDetectionRun swarm = detect_swarm(*sim, {track}, {"epuck"}, s, m);
    ASSERT_EQ(swarm.robots.size(), 1u);
    const DetectionRun& r = swarm.robots[0];
    ASSERT_EQ(r.windows.size(), alone.windows.size());
    for (std::size_t i = 0; i < r.windows.size(); ++i)
      expect_same_window(r.windows[i], alone.windows[i]);
    EXPECT_EQ(r.first_alarm_s, alone.first_alarm_s);
    EXPECT_EQ(swarm.horizon_s, alone.horizon_s);
  }
}

TEST(SwarmDetection, WithRobotsThatDoNotMeetTheFirstRobotsWindowsAreTheSameEitherWay) {
  // Simulated neighbours: the window's one swarm prediction has robot 1 on robot 1's seed of the
  // replayed model (swarm_window_seed(seed, i, 0)); with robots that ignore each other its
  // windows are the same bits.
  const Scene scene = load_scene(SceneFiles{});
  const auto inner = make_simulator(scene);
  const IndependentRobots sim(*inner), other(*inner);  // each records its own starts
  const std::vector<RobotTrack> tracks = three_tracks(scene);
  const DetectorSettings s = small_settings();
  const SwarmDetectionRun replayed =
      detect_swarm(other, tracks, kBodies, s, NeighbourModel::replayed);
  const SwarmDetectionRun simulated =
      detect_swarm(sim, tracks, kBodies, s, NeighbourModel::simulated);
  ASSERT_EQ(replayed.robots[0].windows.size(), simulated.robots[0].windows.size());
  for (std::size_t i = 0; i < replayed.robots[0].windows.size(); ++i)
    expect_same_window(replayed.robots[0].windows[i], simulated.robots[0].windows[i]);
  // Every robot was simulated in each window's one prediction, from its tracked pose at t0.
  for (const DetectionWindow& w : simulated.robots[0].windows) {
    const SwarmStart* start = sim.seen(w.start);
    ASSERT_NE(start, nullptr);
    ASSERT_EQ(start->robots.size(), 3u);
    EXPECT_TRUE(start->replayed.empty());
    for (std::size_t k = 0; k < 3; ++k)
      EXPECT_TRUE(same_bits(start->robots[k].pose, simulated.robots[k].windows[w.index].start));
  }
}

TEST(SwarmDetection, ALostRobotIsReportedLostAndTheOthersGoOnWithItHeld) {
  const Scene scene = load_scene(SceneFiles{});
  const auto inner = make_simulator(scene);
  std::vector<RobotTrack> tracks = three_tracks(scene);
  // Robot 2 (epuck2) is not tracked from 9 s to 11 s: lost at t1 of window 1 and t0 of window 2.
  RobotTrack& lost = tracks[1];
  std::size_t last_before = 0;
  RobotTrack cut;
  cut.source = lost.source;
  for (std::size_t i = 0; i < lost.size(); ++i) {
    if (lost.t_s[i] > 9.0 && lost.t_s[i] < 11.0) continue;
    if (lost.t_s[i] <= 9.0) last_before = cut.size();
    cut.t_s.push_back(lost.t_s[i]);
    cut.pose.push_back(lost.pose[i]);
  }
  lost = cut;
  for (const NeighbourModel m : {NeighbourModel::replayed, NeighbourModel::simulated}) {
    SCOPED_TRACE(to_string(m));
    const IndependentRobots sim(*inner);  // records this model's starts
    const SwarmDetectionRun run = detect_swarm(sim, tracks, kBodies, small_settings(), m);
    for (std::size_t j = 0; j < 3; ++j) {
      for (const DetectionWindow& w : run.robots[j].windows) {
        const bool expect_lost = j == 1 && (w.index == 1 || w.index == 2);
        EXPECT_EQ(w.skipped, expect_lost) << "robot " << j << " window " << w.index;
        if (expect_lost) {
          EXPECT_EQ(
              w.skip_reason.rfind(
                  w.index == 1 ? "lost: no pose at t1 = 10 s" : "lost: no pose at t0 = 10 s", 0),
              0u)
              << w.skip_reason;
        }
      }
    }
    // In window 2 the others' predictions have robot 2 where it was last seen (9 s), held
    // (replayed: until it is tracked again at 11 s).
    const DetectionWindow& w = run.robots[0].windows[2];
    const SwarmStart* start = sim.seen(w.start);
    ASSERT_NE(start, nullptr);
    ASSERT_FALSE(start->replayed.empty());
    const std::vector<Pose2>& held = start->replayed[0].poses;  // robot 2 (the first other)
    ASSERT_FALSE(held.empty());
    EXPECT_TRUE(same_bits(held[0], lost.pose[last_before]));
    if (m == NeighbourModel::replayed) {
      EXPECT_TRUE(same_bits(held[50], lost.pose[last_before]));          // 10.5 s: still lost
      EXPECT_TRUE(same_bits(held[200], pose_at(lost, 12.0, 0.2).pose));  // tracked again
    } else {
      EXPECT_EQ(start->robots.size(), 2u);  // the two tracked robots simulated
      EXPECT_EQ(held.size(), 1u);
    }
  }
}

/// The frames of `tracks` as a frame-lines stream (robot k's pivot poses: the shipped
/// calibration's pivot moved back), bodies interleaved at each time in `order`.
std::string frame_lines_of(const std::vector<RobotTrack>& tracks,
                           const std::vector<std::size_t>& order, const Scene& scene) {
  std::string s = std::string(kFrameLinesHeader) + "\n";
  for (std::size_t i = 0; i < tracks[0].size(); ++i) {
    for (const std::size_t k : order) {
      const Pose2 p = pivot_pose_from_robot(tracks[k].pose[i], scene.calibration.tracking);
      char b[200];
      std::snprintf(b, sizeof b, "%.17g,%s,%.17g,%.17g,%.17g\n", tracks[k].t_s[i],
                    kBodies[k].c_str(), p.x_m, p.y_m, p.theta_rad);
      s += b;
    }
  }
  return s;
}

TEST(SwarmDetection, AStreamGivesTheWindowsOfTheTracksWhateverTheOrderOfItsBodies) {
  const Scene scene = load_scene(SceneFiles{});
  const auto inner = make_simulator(scene);
  const IndependentRobots sim(*inner);
  const std::vector<RobotTrack> tracks = three_tracks(scene);
  DetectorSettings s = small_settings();
  s.keep_endpoints = false;
  test::ScratchDir dir;
  for (const NeighbourModel m : {NeighbourModel::replayed, NeighbourModel::simulated}) {
    // Read back from text, the tracks' poses are the stream's (printed to round trip).
    const std::string path = dir.write("a.csv", frame_lines_of(tracks, {0, 1, 2}, scene));
    const std::vector<RobotTrack> read = read_tracks(path, kBodies, scene.calibration.tracking);
    const SwarmDetectionRun batch = detect_swarm(sim, read, kBodies, s, m);
    const std::string shuffled = dir.write("b.csv", frame_lines_of(tracks, {2, 0, 1}, scene));
    BodyStreamOptions o;
    o.bodies = kBodies;
    o.pivot = scene.calibration.tracking;
    const auto stream = open_body_stream(shuffled, o);
    const SwarmDetectionRun streamed = detect_swarm(sim, *stream, kBodies, s, m);
    for (std::size_t j = 0; j < 3; ++j) {
      ASSERT_EQ(batch.robots[j].windows.size(), streamed.robots[j].windows.size());
      for (std::size_t i = 0; i < batch.robots[j].windows.size(); ++i)
        expect_same_window(batch.robots[j].windows[i], streamed.robots[j].windows[i]);
    }
  }
}

TEST(SwarmDetection, RefusesNoRobotsTwiceOneNameAndMismatchedTracks) {
  const Scene scene = load_scene(SceneFiles{});
  const auto sim = make_simulator(scene);
  const std::vector<RobotTrack> tracks = three_tracks(scene);
  const DetectorSettings s = small_settings();
  const auto refused = [&](const std::vector<RobotTrack>& t, const std::vector<std::string>& b) {
    return test::error_of([&] { detect_swarm(*sim, t, b, s, NeighbourModel::replayed); });
  };
  EXPECT_NE(refused({}, {}).find("bodies"), std::string::npos);
  EXPECT_NE(refused({tracks[0], tracks[1]}, {"a", "a"}).find("'a' is named twice"),
            std::string::npos);
  EXPECT_NE(refused(tracks, {"a", "b"}).find("3 tracks for 2 bodies"), std::string::npos);
  EXPECT_EQ(parse_neighbour_model("simulated"), NeighbourModel::simulated);
  EXPECT_EQ(to_string(parse_neighbour_model("replayed")), "replayed");
  EXPECT_THROW(parse_neighbour_model("sideways"), FieldError);
}

TEST(SwarmDetection, TellsAStaticBodyFromARobotByTheSpanOfItsPositions) {
  const Scene scene = load_scene(SceneFiles{});
  test::ScratchDir dir;
  std::string s = std::string(kFrameLinesHeader) + "\n";
  const RobotTrack robot = test::simulated_track(scene, 10.0, 0.0, 3);
  for (std::size_t i = 0; i < robot.size(); i += 10) {
    char b[200];
    // A marker set that only jitters by the tracking noise (0.3 mm), and a robot that drives.
    std::snprintf(b, sizeof b, "%.17g,arena,%.6f,0,0\n%.17g,epuck,%.17g,%.17g,%.17g\n",
                  robot.t_s[i], (i % 20 == 0 ? 3e-4 : 0.0), robot.t_s[i], robot.pose[i].x_m,
                  robot.pose[i].y_m, robot.pose[i].theta_rad);
    s += b;
  }
  BodyStreamOptions o;
  const auto stream = open_body_stream(dir.write("f.csv", s), o);
  const std::vector<double> spans = body_spans(*stream);
  ASSERT_EQ(stream->bodies(), (std::vector<std::string>{"arena", "epuck"}));
  EXPECT_NEAR(spans[0], 3e-4, 1e-9);
  EXPECT_LT(spans[0], kStaticBodySpanM);
  EXPECT_GE(spans[1], kStaticBodySpanM);
}

}  // namespace swarm_detection_test
}  // namespace
}  // namespace foresight
