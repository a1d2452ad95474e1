// Micro-benchmarks of the minimal model: the controller, the sensor geometry, and a whole
// prediction (100 rollouts x 10 s). Run: build/bench/foresight_bench
#include <benchmark/benchmark.h>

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

}  // namespace
