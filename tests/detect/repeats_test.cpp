// The predicted distribution over time and the repeated-runs analysis, on runs simulated by the
// model (healthy and faulty) and, when ../shared is present, on the recorded repeats.
#include "foresight/detect/repeats.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "foresight/core/error.hpp"
#include "foresight/model/scene.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "foresight/track/floor_track.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

PredictionRequest request(int threads) {
  PredictionRequest r;
  r.start = {0.2, -0.2, M_PI / 4};
  r.horizon_s = 6.0;
  r.samples = 9;
  r.seed = 5;
  r.threads = threads;
  return r;
}

TEST(PredictionOverTime, EndsWhereThePredictorEndsForAnyThreadCount) {
  const Scene scene = load_scene(SceneFiles{});
  const auto sim = make_simulator(scene);
  const PredictionOverTime one = predict_over_time(*sim, request(1), 0.5);
  const PredictionOverTime two = predict_over_time(*sim, request(2), 0.5);
  ASSERT_EQ(one.times_s.size(), 13u);
  EXPECT_DOUBLE_EQ(one.times_s.back(), 6.0);
  for (std::size_t k = 0; k < one.times_s.size(); ++k)
    EXPECT_EQ(std::memcmp(one.poses[k].data(), two.poses[k].data(), 9 * sizeof(Pose2)), 0);
  const Prediction end = predict(*sim, request(2));
  EXPECT_EQ(std::memcmp(one.poses.back().data(), end.endpoints.data(), 9 * sizeof(Pose2)), 0);
  EXPECT_EQ(std::memcmp(&one.mean_m.back(), &end.mean_m, sizeof end.mean_m), 0);
  PredictionRequest mid = request(1);
  mid.horizon_s = 3.0;  // the distribution at 3 s is predict() with a 3 s horizon
  EXPECT_EQ(
      std::memcmp(one.poses[6].data(), predict(*sim, mid).endpoints.data(), 9 * sizeof(Pose2)), 0);
  EXPECT_DOUBLE_EQ(one.poses[0][4].x_m, 0.2);
  EXPECT_THROW(predict_over_time(*sim, request(1), 0.004), InputError);
  EXPECT_THROW(predict_over_time(*sim, request(1), 0.7), InputError);  // does not divide 6 s
}

RobotTrack simulated_run(const Scene& scene, double left_scale, std::uint64_t stream) {
  Scene s = scene;
  if (left_scale != 1.0) s.faults.list.push_back({FaultKind::wheel_scale, kLeftWheel, left_scale});
  const auto sim = make_simulator(s);
  RobotTrack t;
  t.source = "simulated " + std::to_string(stream);
  const Pose2 start{0.2, -0.2, M_PI / 4};
  t.t_s.push_back(0.0);
  t.pose.push_back(start);
  std::vector<TraceRow> trace;
  sim->rollout(start, 1000, 77, stream, &trace);
  for (const TraceRow& r : trace) {
    t.t_s.push_back(double(r.step) * kControlPeriodS);
    t.pose.push_back(r.pose);
  }
  return t;
}

TEST(Repeats, FlagsSimulatedFaultyRunsAndNotHealthyOnes) {
  const Scene scene = load_scene(SceneFiles{});
  const auto sim = make_simulator(scene);
  const std::vector<RobotTrack> healthy{simulated_run(scene, 1.0, 1), simulated_run(scene, 1.0, 2)};
  const std::vector<RobotTrack> faulty{simulated_run(scene, 0.85, 3),
                                       simulated_run(scene, 0.85, 4)};
  RepeatsSettings s;
  s.nominal_start = {0.2, -0.2, M_PI / 4};
  s.horizon_s = 10.0;
  s.samples = 8;
  s.threshold = 0.02;
  const RepeatsResult r = analyse_repeats(*sim, healthy, faulty, s);
  ASSERT_EQ(r.tpr.size(), 21u);
  ASSERT_EQ(r.runs.size(), 4u);
  EXPECT_FALSE(r.runs[1].faulty);
  EXPECT_TRUE(r.runs[2].faulty);
  EXPECT_DOUBLE_EQ(*r.tpr[0], 0.0);  // everyone starts at the nominal pose
  EXPECT_DOUBLE_EQ(*r.tpr.back(), 1.0);
  for (const auto& f : r.fpr) EXPECT_DOUBLE_EQ(*f, 0.0);
  EXPECT_EQ(r.healthy_observed.back(), 2);
  // The last time is 10 s: a run tracked to 10 s is observed there.
  EXPECT_TRUE(r.runs[0].observed.back().has_value());
  // The largest healthy scores are the largest over the healthy runs' grids.
  double max_distance = 0.0;
  for (const std::size_t i : {0u, 1u})
    for (const double d : r.runs[i].distance_m) max_distance = std::max(max_distance, d);
  EXPECT_GT(max_distance, 0.0);
  EXPECT_EQ(r.healthy_max_distance_m, max_distance);
  EXPECT_LT(r.healthy_max_distance_m, s.threshold);  // no false positive, as above
  EXPECT_GT(r.healthy_max_mahalanobis, 0.0);

  s.score = DetectionScore::smoothed;
  EXPECT_THROW(analyse_repeats(*sim, healthy, faulty, s), InputError);
  s.score = DetectionScore::distance;
  EXPECT_THROW(analyse_repeats(*sim, healthy, {}, s), InputError);
}

TEST(Repeats, SeparatesTheRecordedRepeatsAtTenSeconds) {
  const std::string dir = test::shared_path("data/recorded/repeats");
  FORESIGHT_REQUIRE_DATA(dir, "../shared/data/recorded/repeats");
  const Scene scene = load_scene(SceneFiles{});
  const auto sim = make_simulator(scene);
  std::vector<RobotTrack> healthy, faulty;
  for (int i = 0; i < 5; ++i) {
    const std::string n = "_0" + std::to_string(i) + ".tracking.csv";
    healthy.push_back(load_robot_track(dir + "/healthy" + n, "epuck", UpAxis::y, {}));
    faulty.push_back(load_robot_track(dir + "/faulty" + n, "epuck", UpAxis::y, {}));
  }
  RepeatsSettings s;
  s.nominal_start = {0.2, -0.2, M_PI / 4};
  s.horizon_s = 10.0;
  s.step_s = 5.0;
  s.samples = 10;
  s.threshold = 0.03;
  const RepeatsResult r = analyse_repeats(*sim, healthy, faulty, s);
  ASSERT_EQ(r.tpr.size(), 3u);
  // The paper's Fig. 4: after 10 s the faulty runs are out of the circle, the healthy ones in.
  EXPECT_GE(*r.tpr[2], 0.8);
  EXPECT_LE(*r.fpr[2], 0.2);
}

}  // namespace
}  // namespace foresight
