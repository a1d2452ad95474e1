// Controllers with per-rollout state (controller.hpp ControllerRun): the wall follower's state
// machine; a stateful controller's rollouts never share state, in lanes or on threads; the
// thread count does not change bits; the command line picks a controller by name.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "foresight/control/controllers.hpp"
#include "foresight/control/wall_follower.hpp"
#include "foresight/predict/predictor.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

using State = WallFollowerController::State;

ProximityReadings nothing_in_sight() { return {70, 70, 70, 70, 70, 70, 70, 70}; }

TEST(WallFollower, FindsFollowsTurnsAwayAndSearchesAgain) {
  WallFollowerRun run;
  double t = 0.0;
  const auto step = [&](const ProximityReadings& p) {
    const WheelCommand c = run.step(p, t);
    t += kControlPeriodS;
    return c;
  };
  EXPECT_EQ(step(nothing_in_sight()), (WheelCommand{250, 250}));
  EXPECT_EQ(run.state(), State::search);
  ProximityReadings wall = nothing_in_sight();
  wall[2] = 600;  // at the set distance on the right: straight on
  EXPECT_EQ(step(wall), (WheelCommand{250, 250}));
  EXPECT_EQ(run.state(), State::follow);
  wall[2] = 400;  // too far: steer right, 0.25 * 200 = 50
  EXPECT_EQ(step(wall), (WheelCommand{300, 200}));
  ProximityReadings ahead = wall;
  ahead[0] = 1000;
  EXPECT_EQ(step(ahead), (WheelCommand{-200, 200}));
  EXPECT_EQ(run.state(), State::turn);
  ahead[0] = 450;  // clear
  step(ahead);
  EXPECT_EQ(run.state(), State::follow);
  // The wall lost: it keeps following (its memory) for a second, then searches.
  for (int i = 0; i < 99; ++i) step(nothing_in_sight());
  EXPECT_EQ(run.state(), State::follow);
  step(nothing_in_sight());
  step(nothing_in_sight());
  EXPECT_EQ(run.state(), State::search);
  // Turning for ever (something ahead that never clears) gives up after 3 s.
  ahead[0] = 1000;
  step(ahead);
  for (int i = 0; i < 301; ++i) step(ahead);
  EXPECT_EQ(run.state(), State::search);
}

/// Drives for its first 150 control steps, then stops: a controller whose commands depend on
/// how many steps it has seen, so that rollouts sharing one run would stop twice as soon.
class DriveThenStop final : public Controller {
 public:
  std::unique_ptr<ControllerRun> start() const override { return std::make_unique<Run>(); }
  std::string name() const override { return "drive_then_stop"; }

 private:
  class Run final : public ControllerRun {
   public:
    WheelCommand step(const ProximityReadings&, double t_s) override {
      EXPECT_NEAR(t_s, double(steps_) * kControlPeriodS, 1e-12);
      return ++steps_ <= 150 ? WheelCommand{500, 450} : WheelCommand{0, 0};
    }

   private:
    int steps_ = 0;
  };
};

/// `samples` rollouts from `start` for `horizon_s` (seed 1), predicted on one thread and on two.
std::array<Prediction, 2> on_one_and_two_threads(const Simulator& sim, const Pose2& start,
                                                 double horizon_s, int samples) {
  PredictionRequest r;
  r.start = start;
  r.horizon_s = horizon_s;
  r.samples = samples;
  return test::predict_on_one_and_two_threads(sim, r);
}

TEST(StatefulController, RolloutsDoNotShareStateAndThreadsDoNotChangeBits) {
  for (const char* preset : {"minimal", "raycast"}) {
    SceneFiles files;
    files.fidelity = preset;
    Scene scene = load_scene(files);
    scene.controller = std::make_shared<DriveThenStop>();
    const auto sim = make_simulator(scene);
    const Pose2 start{0.0, 0.0, 0.3};
    const auto [one, two] = on_one_and_two_threads(*sim, start, 3.0, 5);
    for (int i = 0; i < 5; ++i) {
      // Each rollout alone, its run fresh: the same bits as among the others.
      const Pose2 alone = sim->rollout(StartPose{start}, 300, 1, std::uint64_t(i), nullptr);
      EXPECT_EQ(test::double_bits(one.endpoints[i].x_m), test::double_bits(alone.x_m)) << preset;
      EXPECT_EQ(test::double_bits(two.endpoints[i].x_m), test::double_bits(alone.x_m)) << preset;
      EXPECT_EQ(test::double_bits(two.endpoints[i].y_m), test::double_bits(alone.y_m)) << preset;
      // 1.5 s of driving at about 0.06 m/s, then stopped: some 9 cm, not 4.5.
      EXPECT_GT(std::hypot(alone.x_m, alone.y_m), 0.07) << preset;
    }
  }
}

TEST(StatefulController, TheWallFollowerGivesTheSameBitsOnOneThreadAsOnTwo) {
  SceneFiles files;
  files.controller = "wall_follower";
  const Scene scene = load_scene(files);
  EXPECT_EQ(scene.controller->name(), "wall_follower");
  const auto sim = make_simulator(scene);
  const Pose2 start{0.25, 0.0, 1.2};  // heading for the wall
  const auto [one, two] = on_one_and_two_threads(*sim, start, 20.0, 16);
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(test::double_bits(one.endpoints[i].x_m), test::double_bits(two.endpoints[i].x_m));
    EXPECT_EQ(test::double_bits(one.endpoints[i].theta_rad),
              test::double_bits(two.endpoints[i].theta_rad));
  }
  // It behaves otherwise than the obstacle avoider from the same start.
  const auto braitenberg = make_simulator(load_scene(SceneFiles{}));
  const Prediction other = on_one_and_two_threads(*braitenberg, start, 20.0, 16)[0];
  EXPECT_GT(std::hypot(other.mean_m[0] - one.mean_m[0], other.mean_m[1] - one.mean_m[1]), 0.01);
}

TEST(StatefulController, TheCommandPicksOneByNameAndRefusesAnUnknownOne) {
  const test::CommandResult r = test::run_foresight(
      "predict --pose 0.25,0,70 --horizon 5 --samples 8 --controller wall_follower --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).at("controller"), "wall_follower");
  const test::CommandResult d = test::run_foresight("predict --pose 0.25,0,70 --horizon 5 --json");
  EXPECT_EQ(nlohmann::json::parse(d.out).at("controller"), "braitenberg");
  test::expect_refused(
      test::run_foresight("predict --pose 0,0,0 --horizon 1 --controller pid --json"),
      "--controller: unknown controller 'pid' (known: braitenberg, wall_follower)");
  EXPECT_EQ(controller_names().size(), 2u);
}

}  // namespace
}  // namespace foresight
