// Loaded meshes kept between runs (model/mesh_cache.hpp): a cached mesh has the bits of a
// loaded one, an entry is what is read back (not a reload in disguise), a damaged entry is
// ignored and replaced, and "off" keeps no cache.
#include "model/mesh_cache.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>

#include "foresight/model/mesh.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

namespace fs = std::filesystem;

/// Sets FORESIGHT_CACHE_DIR for the test's life.
class CacheDir {
 public:
  explicit CacheDir(const std::string& dir) { ::setenv("FORESIGHT_CACHE_DIR", dir.c_str(), 1); }
  ~CacheDir() { ::unsetenv("FORESIGHT_CACHE_DIR"); }
};

std::size_t entries(const std::string& dir) {
  std::size_t n = 0;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
    n += e.path().filename().string().rfind("mesh-", 0) == 0 ? 1 : 0;
  return n;
}

void expect_same_bits(const TriangleMesh& a, const TriangleMesh& b) {
  ASSERT_EQ(a.vertices_m.size(), b.vertices_m.size());
  ASSERT_EQ(a.triangles, b.triangles);
  for (std::size_t i = 0; i < a.vertices_m.size(); ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(test::double_bits(a.vertices_m[i][k]), test::double_bits(b.vertices_m[i][k]));
}

const std::array<double, 3> kUnit{1.0, 1.0, 1.0};

TEST(MeshCache, ACachedMeshHasTheBitsOfALoadedOne) {
  const test::ScratchDir dir;
  const std::string body = test::repo_path("models/epuck/meshes/body.obj");
  TriangleMesh fresh;
  {
    const CacheDir off("off");
    fresh = load_mesh(body, kUnit);
  }
  const CacheDir on(dir.path());
  const TriangleMesh first = load_mesh(body, kUnit);  // loads, and stores
  EXPECT_EQ(entries(dir.path()), 1u);
  const TriangleMesh again = load_mesh(body, kUnit);  // from the cache
  expect_same_bits(fresh, first);
  expect_same_bits(fresh, again);
  EXPECT_EQ(again.source, body);
  // Another scale is another entry.
  load_mesh(body, {2.0, 2.0, 2.0});
  EXPECT_EQ(entries(dir.path()), 2u);
}

TEST(MeshCache, AnEntryIsWhatIsReadBackAndADamagedOneIsReplaced) {
  const test::ScratchDir dir;
  const CacheDir on(dir.path());
  const std::string body = test::repo_path("models/epuck/meshes/body.obj");
  const std::string prism = test::repo_path("models/arena/meshes/obstacle_prism.obj");
  const std::string bytes = test::read_file(body);
  const std::string key = mesh_cache::key(bytes, kUnit);
  // The prism stored under the body's key: loading the body then gives the prism.
  const TriangleMesh prism_mesh = load_mesh(prism, kUnit);
  mesh_cache::store(dir.path(), key, prism_mesh);
  expect_same_bits(load_mesh(body, kUnit), prism_mesh);
  // Damaged: cut short, or not an entry at all: ignored, and replaced by the loaded mesh.
  const std::string entry = dir.file("mesh-" + key + ".bin");
  for (const std::string& damage : {test::read_file(entry).substr(0, 40), std::string("junk")}) {
    std::ofstream(entry, std::ios::binary | std::ios::trunc) << damage;
    const TriangleMesh loaded = load_mesh(body, kUnit);
    EXPECT_NE(loaded.vertices_m.size(), prism_mesh.vertices_m.size());
    ASSERT_TRUE(mesh_cache::find(dir.path(), key, body).has_value());
    expect_same_bits(*mesh_cache::find(dir.path(), key, body), loaded);
  }
}

TEST(MeshCache, OffKeepsNoCache) {
  const test::ScratchDir dir;
  const CacheDir off("off");
  EXPECT_EQ(mesh_cache::folder(), "");
  load_mesh(test::repo_path("models/epuck/meshes/body.obj"), kUnit);
  EXPECT_EQ(test::tree_listing(dir.path()), "");
}

}  // namespace
}  // namespace foresight
