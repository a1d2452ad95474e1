// Loaded meshes kept between runs (see model/mesh_cache.hpp).
#include "model/mesh_cache.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#include "foresight/core/hash.hpp"
#include "foresight/io/interrupt_cleanup.hpp"
#include "io/input_file.hpp"

namespace foresight::mesh_cache {
namespace {

/// The first bytes of an entry: the format, and its version (a new layout is a new name).
constexpr char kMagic[8] = {'F', 'S', 'M', 'E', 'S', 'H', '2', '\n'};
/// An entry: kMagic, the vertex and triangle counts and the checksum (three 64-bit words), then
/// the body: the vertices' coordinates (doubles) and the triangles' indices (32-bit).
constexpr std::size_t kHeaderBytes = sizeof kMagic + 3 * sizeof(std::uint64_t);

std::string entry_path(const std::string& dir, const std::string& key) {
  return dir + "/mesh-" + key + ".bin";
}

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

template <class T>
bool get(const std::string& in, std::size_t& at, T& v) {
  if (in.size() - at < sizeof v) return false;
  std::memcpy(&v, in.data() + at, sizeof v);
  at += sizeof v;
  return true;
}

}  // namespace

std::string folder() {
  const char* env = std::getenv("FORESIGHT_CACHE_DIR");
  if (env != nullptr && *env != '\0') return std::string(env) == "off" ? "" : env;
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  if (xdg != nullptr && *xdg == '/') return std::string(xdg) + "/foresight";
  const char* home = std::getenv("HOME");
  if (home != nullptr && *home == '/') return std::string(home) + "/.cache/foresight";
  return "";
}

std::string key(std::string_view bytes, const std::array<double, 3>& scale) {
  // Two independent 64-bit hashes of the bytes, then the scale's bits and the length.
  const std::uint64_t a = fnv1a(bytes);
  std::uint64_t b = fnv1a(bytes, 0x84222325cbf29ce4ULL ^ bytes.size());
  for (const double s : scale) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &s, sizeof bits);
    b = fnv1a(std::string_view(reinterpret_cast<const char*>(&bits), sizeof bits), b);
  }
  char text[64];
  std::snprintf(text, sizeof text, "%016llx%016llx-%zu", static_cast<unsigned long long>(a),
                static_cast<unsigned long long>(b), bytes.size());
  return text;
}

std::uint64_t entry_checksum(const std::string& key, std::string_view body) {
  return fnv1a(body, fnv1a(key));
}

std::optional<TriangleMesh> find(const std::string& dir, const std::string& key,
                                 const std::string& path) {
  if (dir.empty()) return std::nullopt;
  // Only a regular file is read (a FIFO, a device or a folder is a miss), and only when its size
  // is the one its header gives: nothing is read beyond the mesh limits' largest entry.
  std::optional<io::InputFile> in =
      io::InputFile::try_open(entry_path(dir, key), io::Accept::regular_file);
  if (!in || in->size_bytes() < kHeaderBytes) return std::nullopt;
  std::string bytes;
  if (!in->read_to_end(bytes, kHeaderBytes).empty() || bytes.size() < kHeaderBytes ||
      std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    return std::nullopt;
  std::size_t at = sizeof kMagic;
  std::uint64_t vertices = 0, triangles = 0, sum = 0;
  if (!get(bytes, at, vertices) || !get(bytes, at, triangles) || !get(bytes, at, sum))
    return std::nullopt;
  if (vertices > kMaxMeshVertices || triangles > kMaxMeshTriangles || triangles == 0)
    return std::nullopt;
  const std::uint64_t size =
      kHeaderBytes + vertices * 3 * sizeof(double) + triangles * 3 * sizeof(std::int32_t);
  if (in->size_bytes() != size) return std::nullopt;
  // The header's read took up to a chunk of the body: the rest now, bounded by `size`.
  if (bytes.size() > size || !in->read_to_end(bytes, size - bytes.size()).empty() ||
      bytes.size() != size)
    return std::nullopt;
  if (entry_checksum(key, std::string_view(bytes).substr(kHeaderBytes)) != sum) return std::nullopt;
  TriangleMesh mesh;
  mesh.source = path;
  mesh.vertices_m.resize(vertices);
  mesh.triangles.resize(triangles);
  for (auto& v : mesh.vertices_m) {
    for (double& c : v) {
      if (!get(bytes, at, c) || !std::isfinite(c)) return std::nullopt;
    }
  }
  for (auto& t : mesh.triangles) {
    for (int& i : t) {
      std::int32_t index = 0;
      if (!get(bytes, at, index) || index < 0 || std::uint64_t(index) >= vertices)
        return std::nullopt;
      i = index;
    }
  }
  return mesh;
}

void store(const std::string& dir, const std::string& key, const TriangleMesh& mesh) {
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  std::string body;
  for (const auto& v : mesh.vertices_m)
    for (const double c : v) put(body, c);
  for (const auto& t : mesh.triangles)
    for (const int i : t) put(body, std::int32_t(i));
  std::string out(kMagic, sizeof kMagic);
  put(out, std::uint64_t(mesh.vertices_m.size()));
  put(out, std::uint64_t(mesh.triangles.size()));
  put(out, entry_checksum(key, body));
  out += body;
  const std::string final_path = entry_path(dir, key);
  std::string temporary = final_path + ".tmp.XXXXXX";  // removed on an interrupt too
  const int fd = create_temporary_file(temporary);
  if (fd < 0) return;
  std::size_t written = 0;
  while (written < out.size()) {
    const ssize_t n = ::write(fd, out.data() + written, out.size() - written);
    if (n <= 0) break;
    written += std::size_t(n);
  }
  ::close(fd);
  if (written != out.size() || std::rename(temporary.c_str(), final_path.c_str()) != 0)
    std::filesystem::remove(temporary, ec);
  forget_temporary(temporary);
}

}  // namespace foresight::mesh_cache
