// Micro-benchmarks of the minimal model: the controller, the sensor geometry, and a whole
// prediction (100 rollouts x 10 s) of one robot and of a swarm (minimal, and raycast: the ray
// model's view of the shells). Run: build/bench/foresight_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "core/rng.hpp"
#include "foresight/control/controller.hpp"
#include "foresight/model/scene.hpp"
#include "foresight/predict/predictor.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "sim/kinematic_simulator.hpp"

namespace {

using namespace foresight;

const Scene& minimal_scene() {
  static const Scene scene = load_scene(SceneFiles{});
  return scene;
}

const Scene& raycast_scene() {
  static const Scene scene = [] {
    SceneFiles files;
    files.fidelity = "raycast";
    return load_scene(files);
  }();
  return scene;
}

void BM_ControllerStep(benchmark::State& state) {
  const ObstacleAvoidanceController controller;
  ProximityReadings p{70, 80, 350, 90, 100, 400, 1200, 2000};
  for (auto _ : state) {
    benchmark::DoNotOptimize(p);
    benchmark::DoNotOptimize(controller.step(p));
  }
}
BENCHMARK(BM_ControllerStep);

// The target: 100 rollouts x 10 s on one core, at most 5 ms (50 ns per robot-step).
void BM_PredictMinimal(benchmark::State& state) {
  const auto sim = make_simulator(minimal_scene());
  PredictionRequest request;
  request.start = {0.2, -0.2, M_PI / 4};
  request.horizon_s = 10.0;
  request.samples = 100;
  request.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(predict(*sim, request));
  const double robot_steps = 100.0 * 1000.0;
  // Shown with an SI prefix: "40n" is 40 ns per robot-step.
  state.counters["time_per_robot_step"] =
      benchmark::Counter(robot_steps * double(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PredictMinimal)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Issue 30's cost target: a robot-step of an 8-robot `minimal` swarm at most 2x that of one
// robot. Eight robots scattered over the arena (on a circle of 0.2 m, each heading off the
// tangent), 100 rollouts x 10 s on one thread: predicted together (/8/1: one swarm
// prediction) or each alone in turn (/8/0: eight predictions of one robot, rollouts()); the
// counter is CPU time per robot-step. A third argument 1 runs the `raycast` fidelity instead.
void BM_PredictMinimalSwarm(benchmark::State& state) {
  const auto sim = make_simulator(state.range(2) != 0 ? raycast_scene() : minimal_scene());
  const int robots = static_cast<int>(state.range(0));
  const bool together = state.range(1) != 0;
  std::vector<Pose2> starts;
  for (int j = 0; j < robots; ++j) {
    const double a = 2.0 * M_PI * j / robots;
    starts.push_back({0.2 * std::cos(a), 0.2 * std::sin(a), a + 2.0});
  }
  PredictionRequest request;
  request.horizon_s = 10.0;
  request.samples = 100;
  request.threads = 1;
  for (auto _ : state) {
    if (together) {
      request.start = starts[0];
      request.others.assign(starts.begin() + 1, starts.end());
      benchmark::DoNotOptimize(predict(*sim, request));
    } else {
      for (const Pose2& start : starts) {
        request.start = start;
        benchmark::DoNotOptimize(predict(*sim, request));
      }
    }
  }
  state.counters["time_per_robot_step"] =
      benchmark::Counter(100.0 * 1000.0 * robots * double(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PredictMinimalSwarm)
    ->Args({8, 0, 0})
    ->Args({8, 1, 0})
    ->Args({8, 0, 1})
    ->Args({8, 1, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace
