// Benchmarks of the Bullet-backed fidelities (not timed tests): `raycast` at 1, 3 and 7 rays per
// sensor and `dynamic`, each 100 rollouts x 10 s from the recorded start pose, on 1 and 2
// threads; a `dynamic` swarm of 1 and 5 robots; and one ray-cast reading of all sensors near the
// wall. Targets (issue 3, this 2-core machine): raycast at most 0.2 s, dynamic at most 1.5 s
// with 2 threads.
// Run: build/bench/foresight_bench --benchmark_filter='Raycast|Dynamic'
#include <benchmark/benchmark.h>

#include "foresight/model/scene.hpp"
#include "foresight/predict/predictor.hpp"
#include "foresight/sim/make_simulator.hpp"

namespace {

using namespace foresight;

/// The shipped scene for `preset`; when the shipped calibration has no ray model yet, the ray
/// model's defaults stand in (with a reflectance for the grey panel), as in the tests.
Scene bench_scene(const char* preset, int rays) {
  Scene scene = load_scene(SceneFiles{"", "", "", preset});
  if (!scene.calibration.has_ir_ray) {
    scene.calibration.has_ir_ray = true;
    scene.calibration.ir_ray.reflectance["grey_panel"] = 0.5;
  }
  if (rays > 0) scene.fidelity.rays_per_sensor = rays;
  return scene;
}

void run_prediction(benchmark::State& state, const Scene& scene, int threads) {
  const auto sim = make_simulator(scene);
  PredictionRequest request;
  request.start = {0.2, -0.2, M_PI / 4};
  request.horizon_s = 10.0;
  request.samples = 100;
  request.threads = threads;
  for (auto _ : state) benchmark::DoNotOptimize(predict(*sim, request));
  // Shown with an SI prefix: "2u" is 2 microseconds per robot-step (one 10 ms control step of
  // one rollout).
  state.counters["time_per_robot_step"] =
      benchmark::Counter(100.0 * 1000.0 * double(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Args: rays per sensor, threads.
void BM_PredictRaycast(benchmark::State& state) {
  static const Scene s1 = bench_scene("raycast", 1), s3 = bench_scene("raycast", 3),
                     s7 = bench_scene("raycast", 7);
  const int rays = static_cast<int>(state.range(0));
  run_prediction(state, rays == 1 ? s1 : rays == 3 ? s3 : s7, static_cast<int>(state.range(1)));
}
BENCHMARK(BM_PredictRaycast)
    ->ArgsProduct({{1, 3, 7}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Arg: threads.
void BM_PredictDynamic(benchmark::State& state) {
  static const Scene scene = bench_scene("dynamic", 0);
  run_prediction(state, scene, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_PredictDynamic)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Arg: robots (1 or 5). A swarm of `dynamic` robots from scattered starts (robot 0 the start
// above), 20 swarm rollouts x 10 s on one thread: the cost of a rollout-second of the whole
// swarm and of a robot-step (one 10 ms control step of one robot of one rollout).
void BM_PredictDynamicSwarm(benchmark::State& state) {
  static const Scene scene = bench_scene("dynamic", 0);
  const auto sim = make_simulator(scene);
  const int robots = static_cast<int>(state.range(0));
  PredictionRequest request;
  request.start = {0.2, -0.2, M_PI / 4};
  const Pose2 others[] = {
      {-0.2, 0.2, -M_PI / 2}, {0.2, 0.2, M_PI}, {-0.2, -0.2, 0.0}, {0.0, 0.0, M_PI / 2}};
  for (int j = 1; j < robots; ++j) request.others.push_back(others[j - 1]);
  request.horizon_s = 10.0;
  request.samples = 20;
  request.threads = 1;
  for (auto _ : state) benchmark::DoNotOptimize(predict(*sim, request));
  const double rollout_s = double(request.samples) * request.horizon_s * double(state.iterations());
  state.counters["time_per_rollout_second"] =
      benchmark::Counter(rollout_s, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["time_per_robot_step"] = benchmark::Counter(
      rollout_s * 100.0 * robots, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PredictDynamicSwarm)->Arg(1)->Arg(5)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
