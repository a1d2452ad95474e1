#include "foresight/predict/predictor.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "foresight/core/error.hpp"
#include "foresight/sim/make_simulator.hpp"

namespace foresight {
namespace {

PredictionRequest recorded_start(int threads, std::uint64_t seed) {
  PredictionRequest r;
  r.start = {0.2, -0.2, M_PI / 4};
  r.horizon_s = 20.0;  // long enough to meet the wall, where noise matters most
  r.samples = 37;      // not a multiple of the thread count
  r.seed = seed;
  r.threads = threads;
  return r;
}

bool same_bits(const std::vector<Pose2>& a, const std::vector<Pose2>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Pose2)) == 0;
}

TEST(Predictor, IsBitIdenticalForAnyThreadCount) {
  const Scene scene = load_scene(SceneFiles{});
  const auto sim = make_simulator(scene);
  const Prediction one = predict(*sim, recorded_start(1, 7));
  const Prediction two = predict(*sim, recorded_start(2, 7));
  const Prediction five = predict(*sim, recorded_start(5, 7));
  EXPECT_EQ(one.threads_used, 1);
  EXPECT_EQ(two.threads_used, 2);
  EXPECT_TRUE(same_bits(one.endpoints, two.endpoints));
  EXPECT_TRUE(same_bits(one.endpoints, five.endpoints));
  EXPECT_EQ(std::memcmp(&one.mean_m, &two.mean_m, sizeof one.mean_m), 0);
  EXPECT_EQ(std::memcmp(&one.cov_m2, &two.cov_m2, sizeof one.cov_m2), 0);
}

TEST(Predictor, DifferentSeedsGiveDifferentRollouts) {
  const Scene scene = load_scene(SceneFiles{});
  const auto sim = make_simulator(scene);
  const Prediction a = predict(*sim, recorded_start(2, 1));
  const Prediction b = predict(*sim, recorded_start(2, 2));
  EXPECT_FALSE(same_bits(a.endpoints, b.endpoints));
  // and the rollouts within one prediction differ from each other
  EXPECT_NE(a.endpoints[0].x_m, a.endpoints[1].x_m);
  EXPECT_GT(a.cov_m2[0][0], 0.0);
}

TEST(Predictor, StatisticsAreTheSampleMeanAndCovariance) {
  std::array<double, 2> mean{};
  std::array<std::array<double, 2>, 2> cov{};
  position_statistics({{0, 0, 0}, {2, 0, 0}, {1, 3, 0}}, mean, cov);
  EXPECT_DOUBLE_EQ(mean[0], 1.0);
  EXPECT_DOUBLE_EQ(mean[1], 1.0);
  EXPECT_DOUBLE_EQ(cov[0][0], 1.0);  // (1 + 1 + 0) / 2
  EXPECT_DOUBLE_EQ(cov[1][1], 3.0);  // (1 + 1 + 4) / 2
  EXPECT_DOUBLE_EQ(cov[0][1], 0.0);  // (1 - 1 + 0) / 2
  position_statistics({{5, 6, 0}}, mean, cov);
  EXPECT_DOUBLE_EQ(mean[0], 5.0);
  EXPECT_DOUBLE_EQ(cov[0][0], 0.0);
}

TEST(Predictor, RefusesBadRequests) {
  const Scene scene = load_scene(SceneFiles{});
  const auto sim = make_simulator(scene);
  PredictionRequest r = recorded_start(1, 1);
  r.samples = 0;
  EXPECT_THROW(predict(*sim, r), InputError);
  r = recorded_start(1, 1);
  r.samples = 2000000000;
  EXPECT_THROW(predict(*sim, r), InputError);
  r = recorded_start(1, 1);
  r.horizon_s = -1.0;
  EXPECT_THROW(predict(*sim, r), InputError);
  r.horizon_s = NAN;
  EXPECT_THROW(predict(*sim, r), InputError);
  r = recorded_start(1, 1);
  r.start = {0.5, 0.0, 0.0};
  EXPECT_THROW(predict(*sim, r), InputError);
}

TEST(Predictor, ErrorsNameTheFieldNotAFlag) {
  // The library speaks in fields and units; the command maps them to its flags.
  const auto field_of = [](const PredictionRequest& r) {
    try {
      validate(r);
    } catch (const FieldError& e) {
      EXPECT_EQ(std::string(e.what()), e.field() + " " + e.problem());
      EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
      return e.field();
    }
    return std::string("(accepted)");
  };
  PredictionRequest r = recorded_start(1, 1);
  r.horizon_s = 0.0;
  EXPECT_EQ(field_of(r), "horizon_s");
  r = recorded_start(1, 1);
  r.samples = 0;
  EXPECT_EQ(field_of(r), "samples");
  r = recorded_start(2000, 1);
  EXPECT_EQ(field_of(r), "threads");
  r = recorded_start(1, 1);
  r.start.x_m = INFINITY;
  EXPECT_EQ(field_of(r), "start");
}

TEST(Predictor, HorizonIsWholeControlSteps) {
  const Scene scene = load_scene(SceneFiles{});
  const auto sim = make_simulator(scene);
  PredictionRequest r = recorded_start(1, 1);
  r.horizon_s = 0.123;
  r.samples = 2;
  const Prediction p = predict(*sim, r);
  EXPECT_EQ(p.control_steps, 12);
  EXPECT_NEAR(p.horizon_s, 0.12, 1e-12);
}

}  // namespace
}  // namespace foresight

namespace foresight {
namespace {

TEST(MedianPosition, IsTheMiddleOfEachCoordinateAndIgnoresAFarOutlier) {
  EXPECT_EQ(median_position({}), (std::array<double, 2>{0.0, 0.0}));
  const std::vector<Pose2> odd{{3.0, -1.0, 0.0}, {1.0, 5.0, 0.0}, {2.0, 0.0, 0.0}};
  EXPECT_EQ(median_position(odd), (std::array<double, 2>{2.0, 0.0}));
  // One rollout 100 m away moves the mean by 25 m and the median not beyond its neighbours.
  const std::vector<Pose2> even{
      {1.0, 1.0, 0.0}, {2.0, 2.0, 0.0}, {3.0, 3.0, 0.0}, {100.0, -100.0, 0.0}};
  EXPECT_EQ(median_position(even), (std::array<double, 2>{2.5, 1.5}));
}

}  // namespace
}  // namespace foresight
