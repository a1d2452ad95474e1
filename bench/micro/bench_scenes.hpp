#pragma once
// Scenes shared by the micro-benchmarks: the shipped robot and arena, one scene per fidelity
// preset, built once. The calibration is the shipped one unless FORESIGHT_BENCH_CALIBRATION
// names another file (the ray fidelities need one with an `ir_ray` section).
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "foresight/model/scene.hpp"

namespace foresight::bench {

/// The scene of preset `fidelity`, with `rays` rays per sensor when rays > 0. Throws
/// InputError when a file cannot be loaded.
inline const Scene& bench_scene(const std::string& fidelity, int rays = 0) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<Scene>> scenes;
  const std::lock_guard<std::mutex> lock(mutex);
  const std::string key = fidelity + "/" + std::to_string(rays);
  auto it = scenes.find(key);
  if (it == scenes.end()) {
    SceneFiles files;
    files.fidelity = fidelity;
    if (const char* c = std::getenv("FORESIGHT_BENCH_CALIBRATION")) files.calibration_yaml = c;
    auto scene = std::make_unique<Scene>(load_scene(files));
    if (rays > 0) scene->fidelity.rays_per_sensor = rays;
    it = scenes.emplace(key, std::move(scene)).first;
  }
  return *it->second;
}

}  // namespace foresight::bench
