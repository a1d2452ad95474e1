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
#include "sim/kinematic_simulator.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

/// One golden: `preset` predicted with `samples` rollouts, pinned under `name`.
struct GoldenCase {
  const char* name;
  const char* preset;
  int samples;
};

/// Six rollouts of each preset; and 19 of each kinematic preset (the simulator with lanes),
/// which on one thread run as two groups of eight AVX2 lanes, a pair of SSE2 lanes and one
/// alone, and on two threads (10 and 9) as eight and a pair, and eight and one: every width,
/// and each rollout in another width on one thread than on two. Without AVX2 the same 19 run
/// in pairs and one alone, to the same bits.
constexpr int kEveryWidthSamples = 19;
const GoldenCase kCases[] = {{"minimal", "minimal", 6},
                             {"raycast", "raycast", 6},
                             {"dynamic", "dynamic", 6},
                             {"minimal_19", "minimal", kEveryWidthSamples},
                             {"raycast_19", "raycast", kEveryWidthSamples}};

std::string golden_path() { return test::repo_path("tests/golden/predict.txt"); }

/// FNV-1a over the bytes of every endpoint.
std::uint64_t hash_endpoints(const std::vector<Pose2>& endpoints) {
  std::uint64_t h = 1469598103934665603ULL;
  const auto* bytes = reinterpret_cast<const unsigned char*>(endpoints.data());
  for (std::size_t i = 0; i < endpoints.size() * sizeof(Pose2); ++i)
    h = (h ^ bytes[i]) * 1099511628211ULL;
  return h;
}

PredictionRequest request(int samples) {
  PredictionRequest r;
  r.start = {0.2, -0.2, M_PI / 4};
  r.horizon_s = 12.0;  // past the first encounter with the wall
  r.samples = samples;
  r.seed = 20261212;
  return r;
}

Scene scene_of(const std::string& preset) {
  SceneFiles files;
  files.fidelity = preset;
  return load_scene(files);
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
  for (const GoldenCase& c : kCases) {
    const auto sim = make_simulator(scene_of(c.preset));
    const auto [one, two] = test::predict_on_one_and_two_threads(*sim, request(c.samples));
    test::expect_same_endpoint_bits(one, two, std::string(c.name) + ": 1 and 2 threads");
    const std::string h = hex(hash_endpoints(one.endpoints));
    fresh << c.name << " " << h << "\n";
    if (!update) {
      ASSERT_TRUE(goldens.count(c.name)) << "no golden for " << c.name << " in " << golden_path();
      EXPECT_EQ(goldens.at(c.name), h)
          << c.name << ": results changed; if that is on purpose, rerun with "
          << "FORESIGHT_UPDATE_GOLDENS=1 and commit " << golden_path();
    }
  }
  if (update) std::ofstream(golden_path()) << fresh.str();
}

/// The 19 rollouts cover the kinematic simulator's widest lanes twice over (so that one thread
/// and two split them differently), a pair and one alone, on this machine.
TEST(Golden, TheEveryWidthGoldenCoversEveryLaneWidth) {
  const KinematicSimulator sim(scene_of("minimal"));
  EXPECT_GE(kEveryWidthSamples, 2 * sim.lanes() + 2 + 1);
  EXPECT_EQ(kEveryWidthSamples % sim.lanes() % 2, 1);  // a pair and one alone after the lanes
}

}  // namespace
}  // namespace foresight
