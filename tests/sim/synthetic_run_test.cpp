// Synthetic labelled runs (sim/synthetic_run.hpp): written in the recorded runs'
// formats, they read back to the simulated run within the tracking's noise.
#include "sim/synthetic_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "foresight/core/error.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "foresight/track/floor_track.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {
namespace synthetic_run_test {

SyntheticRunRequest request_of(double duration_s, double dropout_rate, std::uint64_t seed = 3) {
  SyntheticRunRequest r;
  r.start = {0.05, -0.1, 0.4};
  r.duration_s = duration_s;
  r.dropout_rate = dropout_rate;
  r.seed = seed;
  r.take_name = "synthetic_test";
  return r;
}

TEST(SyntheticRun, ReadsBackAsTheSimulatedRunWithinTheTrackingNoise) {
  const Scene scene = load_scene(SceneFiles{});
  const SyntheticRunRequest request = request_of(20.0, 0.05);
  const SyntheticRun run = synthesize_run(scene, request);
  // The rollout is simulate's: stream 0 of the seed, from the start at rest.
  std::vector<TraceRow> trace;
  make_simulator(scene)->rollout(request.start, 2000, request.seed, 0, &trace);
  ASSERT_EQ(run.trace.size(), trace.size());
  EXPECT_EQ(std::memcmp(&run.trace.back().pose, &trace.back().pose, sizeof(Pose2)), 0);

  test::ScratchDir dir;
  const std::string tracking = dir.write("run.tracking.csv", format_motive_csv(run.tracking));
  const std::string onboard = dir.write("run.onboard.csv", format_onboard_log(run.onboard));
  const MotiveTake take = read_motive_csv(tracking);
  EXPECT_EQ(take.take_name, "synthetic_test");
  EXPECT_DOUBLE_EQ(take.export_frame_rate_hz, 120.0);
  ASSERT_EQ(take.bodies.size(), 2u);
  EXPECT_EQ(take.bodies[0].name, "arena");
  EXPECT_EQ(take.bodies[0].valid_count(), 2401u);  // 0 to 20 s at 120 Hz, never dropped
  const TrackedBody& epuck = find_body(take, "epuck");
  ASSERT_EQ(epuck.samples.size(), 2401u);
  // Dropped frames: 5 % of them, binomially (sd 10.7 frames): within 5 sd.
  const double dropped = double(epuck.samples.size() - epuck.valid_count());
  EXPECT_NEAR(dropped, 0.05 * 2401, 54.0);

  // Every 6th frame (50 ms) falls on a control step: the tracked pivot is there, give or take
  // the tracking's noise.
  const FloorTrack floor = to_floor_track(epuck, UpAxis::y);
  const double sd_m = scene.calibration.spread.tracking_position_sd_m;
  const double sd_rad = scene.calibration.spread.tracking_heading_sd_rad;
  const double px = scene.calibration.tracking.pivot_x_m, py = scene.calibration.tracking.pivot_y_m;
  double sum2_m2 = 0.0, sum2_rad2 = 0.0, worst_m = 0.0;
  int n = 0;
  for (std::size_t f = 6; f < floor.size(); f += 6) {
    if (!floor.valid[f]) continue;
    const Pose2& p = trace[f / 6 * 5 - 1].pose;  // the pose after step 5 f / 6
    const double c = std::cos(p.theta_rad), s = std::sin(p.theta_rad);
    const double ex = floor.pose[f].x_m - (p.x_m + c * px - s * py);
    const double ey = floor.pose[f].y_m - (p.y_m + s * px + c * py);
    const double eh = wrap_angle(floor.pose[f].theta_rad - p.theta_rad);
    sum2_m2 += ex * ex + ey * ey;
    sum2_rad2 += eh * eh;
    worst_m = std::max({worst_m, std::abs(ex), std::abs(ey)});
    ++n;
  }
  ASSERT_GT(n, 350);
  EXPECT_NEAR(std::sqrt(sum2_m2 / (2 * n)), sd_m, 0.15 * sd_m);  // sd's standard error: 2.6 %
  EXPECT_NEAR(std::sqrt(sum2_rad2 / n), sd_rad, 0.2 * sd_rad);   // 3.7 %
  EXPECT_LT(worst_m, 6.0 * sd_m);
  // The on-board log: per control step what the controller read and gave.
  const OnboardLog log = read_onboard_log(onboard);
  ASSERT_EQ(log.size(), 2000u);
  for (std::size_t k = 0; k < log.size(); k += 97) {
    EXPECT_NEAR(log.t_s[k], double(k) * 0.01, 1e-9);
    EXPECT_EQ(log.ir[k], trace[k].ir);
    EXPECT_EQ(log.left_steps_s[k], trace[k].command.left_steps_s);
    EXPECT_EQ(log.right_steps_s[k], trace[k].command.right_steps_s);
  }
}

TEST(SyntheticRun, IsDeterministicAndItsRecordingNoiseDoesNotDependOnTheDropouts) {
  const Scene scene = load_scene(SceneFiles{});
  const SyntheticRun a = synthesize_run(scene, request_of(3.0, 0.2));
  const SyntheticRun b = synthesize_run(scene, request_of(3.0, 0.2));
  EXPECT_EQ(format_motive_csv(a.tracking), format_motive_csv(b.tracking));
  EXPECT_EQ(format_onboard_log(a.onboard), format_onboard_log(b.onboard));
  const SyntheticRun other_seed = synthesize_run(scene, request_of(3.0, 0.2, 4));
  EXPECT_NE(format_motive_csv(a.tracking), format_motive_csv(other_seed.tracking));
  const SyntheticRun none = synthesize_run(scene, request_of(3.0, 0.0));
  const TrackedBody &dropping = a.tracking.bodies[1], &keeping = none.tracking.bodies[1];
  EXPECT_EQ(keeping.valid_count(), keeping.samples.size());
  EXPECT_LT(dropping.valid_count(), dropping.samples.size());
  for (std::size_t f = 0; f < dropping.samples.size(); ++f)
    if (dropping.samples[f].valid) EXPECT_EQ(dropping.samples[f].x_m, keeping.samples[f].x_m);
  // A dropped frame is a row with the robot's cells empty, as real exports have.
  const std::string text = format_motive_csv(a.tracking);
  EXPECT_NE(text.find(",,,,,,,,\n"), std::string::npos);
}

TEST(SyntheticRun, ALabelledFaultShowsInTheLogFromItsOnset) {
  Scene scene = load_scene(SceneFiles{});
  const SyntheticRun healthy = synthesize_run(scene, request_of(8.0, 0.0));
  scene.faults = parse_faults("left=0.85@5,ir2=dead@6");
  const SyntheticRun faulty = synthesize_run(scene, request_of(8.0, 0.0));
  const OnboardLog &h = healthy.onboard, &f = faulty.onboard;
  ASSERT_EQ(h.size(), f.size());
  for (std::size_t k = 0; k < 500; ++k) {
    EXPECT_EQ(f.left_steps_s[k], h.left_steps_s[k]);
    EXPECT_EQ(f.ir[k], h.ir[k]);
  }
  EXPECT_EQ(f.left_steps_s[500], round_half_away_from_zero(h.left_steps_s[500] * 0.85));
  for (std::size_t k = 600; k < f.size(); ++k) EXPECT_EQ(f.ir[k][2], kDeadIrReading);
  // The tracking before the onset is the healthy tracking.
  for (std::size_t i = 0; i < 600; ++i)  // frames to 5 s
    EXPECT_EQ(faulty.tracking.bodies[1].samples[i].x_m, healthy.tracking.bodies[1].samples[i].x_m);
}

TEST(SyntheticRun, RefusesABadRequestNamingItsField) {
  const Scene scene = load_scene(SceneFiles{});
  const auto field_of = [&](const SyntheticRunRequest& r) {
    try {
      synthesize_run(scene, r);
    } catch (const FieldError& e) {
      return e.field();
    } catch (const InputError&) {
      return std::string("(no field)");
    }
    return std::string("(accepted)");
  };
  SyntheticRunRequest r = request_of(1.0, 0.0);
  r.duration_s = 0.0;
  EXPECT_EQ(field_of(r), "duration_s");
  r.duration_s = 3601.0;
  EXPECT_EQ(field_of(r), "duration_s");
  r = request_of(1.0, 1.0);
  EXPECT_EQ(field_of(r), "dropout_rate");
  r = request_of(1.0, -0.1);
  EXPECT_EQ(field_of(r), "dropout_rate");
  r = request_of(1.0, 0.0);
  r.tracking_rate_hz = 0.0;
  EXPECT_EQ(field_of(r), "tracking_rate_hz");
  r.tracking_rate_hz = NAN;
  EXPECT_EQ(field_of(r), "tracking_rate_hz");
  r = request_of(1.0, 0.0);
  r.take_name = "a,b";
  EXPECT_EQ(field_of(r), "take_name");
  r = request_of(1.0, 0.0);
  r.body = "arena";
  EXPECT_EQ(field_of(r), "body");
  r = request_of(1.0, 0.0);
  r.start = {0.5, 0.0, 0.0};  // outside the arena
  EXPECT_EQ(field_of(r), "(no field)");
}

TEST(SyntheticRun, TheWritersRefuseWhatTheReadersWouldRefuse) {
  OnboardLog log;
  EXPECT_THROW(format_onboard_log(log), InputError);  // no rows
  log.t_s = {0.0};
  log.ir = {ProximityReadings{}};
  log.left_steps_s = {1001};
  log.right_steps_s = {0};
  EXPECT_THROW(format_onboard_log(log), InputError);
  log.left_steps_s = {0};
  log.ir[0][4] = 4096;
  EXPECT_THROW(format_onboard_log(log), InputError);
  log.ir[0][4] = 0;
  EXPECT_NO_THROW(format_onboard_log(log));
  log.t_s.push_back(0.0004);  // the same millisecond
  log.ir.push_back({});
  log.left_steps_s.push_back(0);
  log.right_steps_s.push_back(0);
  EXPECT_THROW(format_onboard_log(log), InputError);

  MotiveTake take;
  EXPECT_THROW(format_motive_csv(take), InputError);
  take.bodies.resize(2);
  take.bodies[0].name = "a";
  take.bodies[1].name = "b";
  take.bodies[0].samples = {TrackedSample{0, 0.0}, TrackedSample{1, 0.01}};
  take.bodies[1].samples = {TrackedSample{0, 0.0}};
  EXPECT_THROW(format_motive_csv(take), InputError);  // not the same frames
  take.bodies[1].samples.push_back(TrackedSample{1, 0.01});
  EXPECT_NO_THROW(format_motive_csv(take));
  take.bodies[1].name = "b,c";
  EXPECT_THROW(format_motive_csv(take), InputError);
}

}  // namespace synthetic_run_test
}  // namespace
}  // namespace foresight
