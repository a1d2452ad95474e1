// Micro-benchmarks of the MuJoCo peer (bench/mujoco_peer.hpp): one physics step, one reading of
// the eight sensors, and a 10 s rollout, at the `dynamic` preset's physics step and rays.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>

#include "core/rng.hpp"
#include "foresight/core/error.hpp"
#include "micro/bench_scenes.hpp"
#include "peer/mujoco_peer.hpp"

namespace {

using namespace foresight;
using foresight::bench::MujocoPeer;
using foresight::bench::MujocoPeerWorld;

/// The peer for the dynamic preset with `rays` rays per sensor, or null (with the reason in
/// state) when the scene cannot be built.
const MujocoPeer* peer_or_skip(benchmark::State& state, int rays) {
  try {
    static std::map<int, std::unique_ptr<MujocoPeer>> peers;
    auto& p = peers[rays];
    if (!p) {
      bench::MujocoPeerSettings s;
      s.rays_per_sensor = rays;
      p = std::make_unique<MujocoPeer>(bench::bench_scene("dynamic", rays), s);
    }
    return p.get();
  } catch (const InputError& e) {
    state.SkipWithError(e.what());
    return nullptr;
  }
}

void BM_MujocoPeerPhysicsStep(benchmark::State& state) {
  const MujocoPeer* peer = peer_or_skip(state, 7);
  if (peer == nullptr) return;
  MujocoPeerWorld world(*peer, {0.0, 0.0, 0.3});
  for (auto _ : state) world.physics_step(1.2, 1.0);
  benchmark::DoNotOptimize(world.pose());
}
BENCHMARK(BM_MujocoPeerPhysicsStep);

void BM_MujocoPeerSensorReading(benchmark::State& state) {
  const MujocoPeer* peer = peer_or_skip(state, static_cast<int>(state.range(0)));
  if (peer == nullptr) return;
  const MujocoPeerWorld world(*peer, {0.33, 0.0, 0.2});  // near the wall: rays hit
  Rng rng(1, 0);
  ProximityReadings out{};
  for (auto _ : state) {
    world.read_sensors(rng, out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_MujocoPeerSensorReading)->Arg(1)->Arg(7);

void BM_MujocoPeerRollout10s(benchmark::State& state) {
  const MujocoPeer* peer = peer_or_skip(state, 7);
  if (peer == nullptr) return;
  std::uint64_t stream = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(peer->rollout({0.2, -0.2, M_PI / 4}, 1000, 1, stream++, nullptr));
  state.counters["time_per_robot_step"] =
      benchmark::Counter(1000.0 * double(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_MujocoPeerRollout10s)->Unit(benchmark::kMillisecond);

}  // namespace
