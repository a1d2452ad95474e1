// Micro-benchmarks of the simulators' parts: one Bullet ray test against the arena, one reading
// of the eight sensors per IR model, and one control step (10 ms of world time) per fidelity.
// The ray fidelities need a calibration with an `ir_ray` section: set
// FORESIGHT_BENCH_CALIBRATION when the shipped one has none (they are skipped otherwise).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <memory>

#include "core/rng.hpp"
#include "foresight/core/error.hpp"
#include "foresight/predict/predictor.hpp"
#include "foresight/rollout/simulator.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "micro/bench_scenes.hpp"
#include "rollout/ir_sensors.hpp"
#include "sim/bullet/scenery.hpp"
#include "sim/kinematic_simulator.hpp"

namespace {

using namespace foresight;

/// The scene of `fidelity`, or null (with the reason in state) when it cannot be built.
const Scene* scene_or_skip(benchmark::State& state, const std::string& fidelity) {
  try {
    const Scene& s = bench::bench_scene(fidelity);
    require_ray_calibration(s);
    return &s;
  } catch (const InputError& e) {
    state.SkipWithError(e.what());
    return nullptr;
  }
}

// One ray from a sensor near the wall to it: Bullet's BVH triangle-mesh ray test.
void BM_BulletRayTest(benchmark::State& state) {
  const Scene* scene = scene_or_skip(state, "raycast");
  if (scene == nullptr) return;
  const Scenery scenery(scene->arena, &scene->calibration.ir_ray, scene->calibration.source);
  const Vec3 from{0.35, 0.0, 0.033};
  const Vec3 dir{std::cos(0.3), std::sin(0.3), 0.0};
  for (auto _ : state) benchmark::DoNotOptimize(scenery.cast(from, dir, 0.12));
}
BENCHMARK(BM_BulletRayTest);

// The minimal model's eight lookup sensors (a ray against the wall circle each), near the wall.
void BM_SensorReadingMinimal(benchmark::State& state) {
  const KinematicSimulator sim(bench::bench_scene("minimal"));
  Rng rng(1, 0);
  ProximityReadings out{};
  const Pose2 pose{0.33, 0.0, 0.2};
  for (auto _ : state) {
    sim.read_sensors(pose, rng, out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_SensorReadingMinimal);

// The ray model's eight sensors, `rays` Bullet rays each, near the wall, with the scenery the
// kinematic ray-cast simulator builds (rays only where a planar robot's sensors can be).
void BM_SensorReadingRayModel(benchmark::State& state) {
  const Scene* base = scene_or_skip(state, "raycast");
  if (base == nullptr) return;
  const Scene& scene = bench::bench_scene("raycast", static_cast<int>(state.range(0)));
  const IrSensors sensors(
      scene, std::make_shared<Scenery>(scene.arena, &scene.calibration.ir_ray,
                                       scene.calibration.source,
                                       ray_origins(scene.robot, Dynamics::kinematic)));
  Rng rng(1, 0);
  ProximityReadings out{};
  const RigidTransform X_WB = RigidTransform::planar({0.33, 0.0, 0.2});
  for (auto _ : state) {
    sensors.read(X_WB, rng, out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_SensorReadingRayModel)->Arg(1)->Arg(7);

// One control step (10 ms) of a rollout of each preset, setup excluded: each iteration times a
// rollout of 101 steps minus one of 1 step from the same start and seed.
void BM_ControlStep(benchmark::State& state, const char* fidelity) {
  const Scene* scene = scene_or_skip(state, fidelity);
  if (scene == nullptr) return;
  std::unique_ptr<Simulator> sim;
  try {
    sim = make_simulator(*scene);
  } catch (const InputError& e) {
    state.SkipWithError(e.what());
    return;
  }
  const Pose2 start{0.2, -0.2, M_PI / 4};
  std::uint64_t stream = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(sim->rollout(start, 1, 1, stream, nullptr));
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(sim->rollout(start, 101, 1, stream, nullptr));
    const auto t2 = std::chrono::steady_clock::now();
    ++stream;
    state.SetIterationTime(std::chrono::duration<double>((t2 - t1) - (t1 - t0)).count() / 100.0);
  }
}
BENCHMARK_CAPTURE(BM_ControlStep, minimal, "minimal")->UseManualTime();
BENCHMARK_CAPTURE(BM_ControlStep, raycast, "raycast")->UseManualTime();
BENCHMARK_CAPTURE(BM_ControlStep, dynamic, "dynamic")
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

// A whole prediction of each preset: 10 rollouts x 10 s on one thread.
void BM_PredictPreset(benchmark::State& state, const char* fidelity) {
  const Scene* scene = scene_or_skip(state, fidelity);
  if (scene == nullptr) return;
  const auto sim = make_simulator(*scene);
  PredictionRequest request;
  request.start = {0.2, -0.2, M_PI / 4};
  request.horizon_s = 10.0;
  request.samples = 10;
  request.threads = 1;
  for (auto _ : state) benchmark::DoNotOptimize(predict(*sim, request));
  state.counters["time_per_robot_step"] =
      benchmark::Counter(10.0 * 1000.0 * double(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_PredictPreset, raycast, "raycast")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PredictPreset, dynamic, "dynamic")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

}  // namespace
