// Loaded meshes kept between runs (model/mesh_cache.hpp): a cached mesh has the bits of a
// loaded one, an entry is what is read back (not a reload in disguise), a damaged entry (cut
// short, or one byte of its body changed) is ignored and replaced, an entry that is a FIFO, a
// device, a folder or far too large is a miss that ends at once, and "off" keeps no cache.
#include "model/mesh_cache.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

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

/// The mesh at `path` loaded with no cache.
TriangleMesh loaded_without_cache(const std::string& path) {
  const CacheDir off("off");
  return load_mesh(path, kUnit);
}

TEST(MeshCache, ACachedMeshHasTheBitsOfALoadedOne) {
  const test::ScratchDir dir;
  const std::string body = test::repo_path("models/epuck/meshes/body.obj");
  const TriangleMesh fresh = loaded_without_cache(body);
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

TEST(MeshCache, AnEntryDamagedInItsBodyIsIgnoredAndReplaced) {
  const test::ScratchDir dir;
  const std::string body = test::repo_path("models/epuck/meshes/body.obj");
  const TriangleMesh fresh = loaded_without_cache(body);
  const CacheDir on(dir.path());
  load_mesh(body, kUnit);  // stores the entry
  const std::string entry =
      dir.file("mesh-" + mesh_cache::key(test::read_file(body), kUnit) + ".bin");
  const std::string sound = test::read_file(entry);
  // One byte of a coordinate (still a finite number), of the last index (still in range), of
  // the checksum: the size and the structure intact.
  for (const std::size_t at : {std::size_t{32 + 3}, sound.size() - 4, std::size_t{30}}) {
    std::string damaged = sound;
    damaged[at] = static_cast<char>(damaged[at] ^ 0x01);
    std::ofstream(entry, std::ios::binary | std::ios::trunc) << damaged;
    expect_same_bits(load_mesh(body, kUnit), fresh);
    EXPECT_EQ(test::read_file(entry), sound) << "replaced by the loaded mesh's, damage at " << at;
  }
}

TEST(MeshCache, EntriesThatAreNotRegularFilesOrTooLargeAreMissesThatEndAtOnce) {
  const std::string body = test::repo_path("models/epuck/meshes/body.obj");
  const TriangleMesh fresh = loaded_without_cache(body);
  const std::string name = "mesh-" + mesh_cache::key(test::read_file(body), kUnit) + ".bin";
  for (const std::string kind : {"fifo", "device", "directory", "huge"}) {
    const test::ScratchDir dir;
    const std::string entry = dir.file(name);
    if (kind == "fifo") ASSERT_EQ(::mkfifo(entry.c_str(), 0600), 0);
    if (kind == "device") ASSERT_EQ(::symlink("/dev/zero", entry.c_str()), 0);
    if (kind == "directory") fs::create_directory(entry);
    if (kind == "huge") {  // 400 MB (sparse) behind a sound header: refused by its size
      const std::string header = std::string("FSMESH2\n") + std::string(24, '\0');
      std::ofstream(entry, std::ios::binary) << header;
      fs::resize_file(entry, std::uintmax_t{400} << 20);
    }
    const CacheDir on(dir.path());
    EXPECT_FALSE(mesh_cache::find(dir.path(), mesh_cache::key(test::read_file(body), kUnit), body))
        << kind;
    expect_same_bits(load_mesh(body, kUnit), fresh);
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
