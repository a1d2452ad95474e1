// Determinism goldens: the bits of `predict` for each preset are pinned by a hash, so that a
// change that alters results has to update tests/golden/predict.txt on purpose:
//   FORESIGHT_UPDATE_GOLDENS=1 build/tests/foresight_tests --gtest_filter=Golden.*
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "foresight/predict/predictor.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

const char* const kPresets[] = {"minimal", "raycast", "dynamic"};

std::string golden_path() { return test::repo_path("tests/golden/predict.txt"); }

/// FNV-1a over the bytes of every endpoint.
std::uint64_t hash_endpoints(const std::vector<Pose2>& endpoints) {
  std::uint64_t h = 1469598103934665603ULL;
  const auto* bytes = reinterpret_cast<const unsigned char*>(endpoints.data());
  for (std::size_t i = 0; i < endpoints.size() * sizeof(Pose2); ++i)
    h = (h ^ bytes[i]) * 1099511628211ULL;
  return h;
}

Prediction run(const std::string& preset, int threads) {
  SceneFiles files;
  files.fidelity = preset;
  const Scene scene = load_scene(files);
  const auto sim = make_simulator(scene);
  PredictionRequest r;
  r.start = {0.2, -0.2, M_PI / 4};
  r.horizon_s = 12.0;  // past the first encounter with the wall
  r.samples = 6;
  r.seed = 20261212;
  r.threads = threads;
  return predict(*sim, r);
}

std::map<std::string, std::string> read_goldens() {
  std::map<std::string, std::string> g;
  std::ifstream in(golden_path());
  std::string name, hash;
  while (in >> name >> hash) g[name] = hash;
  return g;
}

std::string hex(std::uint64_t h) {
  std::ostringstream s;
  s << std::hex << h;
  return s.str();
}

TEST(Golden, PredictBitsArePinnedForEveryPresetAndIndependentOfThreads) {
  const bool update = std::getenv("FORESIGHT_UPDATE_GOLDENS") != nullptr;
  const auto goldens = read_goldens();
  std::ostringstream fresh;
  for (const char* preset : kPresets) {
    const Prediction one = run(preset, 1), two = run(preset, 2);
    ASSERT_EQ(one.endpoints.size(), two.endpoints.size());
    EXPECT_EQ(std::memcmp(one.endpoints.data(), two.endpoints.data(),
                          one.endpoints.size() * sizeof(Pose2)),
              0)
        << preset << ": 1 and 2 threads differ";
    const std::string h = hex(hash_endpoints(one.endpoints));
    fresh << preset << " " << h << "\n";
    if (!update) {
      ASSERT_TRUE(goldens.count(preset)) << "no golden for " << preset << " in " << golden_path();
      EXPECT_EQ(goldens.at(preset), h)
          << preset << ": results changed; if that is on purpose, rerun with "
          << "FORESIGHT_UPDATE_GOLDENS=1 and commit " << golden_path();
    }
  }
  if (update) std::ofstream(golden_path()) << fresh.str();
}

}  // namespace
}  // namespace foresight
