// Mesh loading: the only file that sees assimp.
#include "foresight/model/mesh.hpp"

#include <assimp/DefaultIOSystem.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <assimp/IOStream.hpp>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "foresight/core/error.hpp"
#include "io/file_checks.hpp"
#include "io/input_file.hpp"
#include "model/mesh_cache.hpp"
#include "model/xml_scan.hpp"

namespace foresight {
namespace {

/// A file's bytes, read whole when it was first opened, served from memory: no read can block
/// or see the file grow.
class BytesStream final : public Assimp::IOStream {
 public:
  explicit BytesStream(std::shared_ptr<const std::string> bytes) : bytes_(std::move(bytes)) {}
  size_t Read(void* buffer, size_t size, size_t count) override {
    if (size == 0) return 0;
    const size_t n = std::min(count, (bytes_->size() - at_) / size);
    if (n > 0) std::memcpy(buffer, bytes_->data() + at_, n * size);
    at_ += n * size;
    return n;
  }
  size_t Write(const void*, size_t, size_t) override { return 0; }
  aiReturn Seek(size_t offset, aiOrigin origin) override {
    const size_t size = bytes_->size();
    size_t to = 0;
    if (origin == aiOrigin_SET) {
      to = offset;
    } else if (origin == aiOrigin_CUR) {
      if (offset > size - at_) return aiReturn_FAILURE;
      to = at_ + offset;
    } else {
      if (offset > size) return aiReturn_FAILURE;
      to = size - offset;
    }
    if (to > size) return aiReturn_FAILURE;
    at_ = to;
    return aiReturn_SUCCESS;
  }
  size_t Tell() const override { return at_; }
  size_t FileSize() const override { return bytes_->size(); }
  void Flush() override {}

 private:
  std::shared_ptr<const std::string> bytes_;
  size_t at_ = 0;
};

/// Reads the regular file `file` whole into `bytes`, refusing anything else (a FIFO is opened
/// without blocking and refused) and more than `budget` bytes; "" or what is wrong with it.
std::string read_regular_file(const char* file, std::uintmax_t budget, std::string& bytes) {
  std::string problem;
  std::optional<io::InputFile> in =
      io::InputFile::try_open(file, io::Accept::regular_file, &problem);
  if (!in) return problem;
  // Read at most one byte past the budget: the file may grow while it is read.
  if (in->size_bytes() <= budget) problem = in->read_to_end(bytes, budget);
  if (problem.empty() && (in->size_bytes() > budget || bytes.size() > budget)) {
    problem = "takes the mesh past " + std::to_string(kMaxMeshBytes >> 20) +
              " MiB read in all (the most a mesh may read)";
  }
  return problem;
}

/// The files assimp reads for one mesh (the mesh and what it names, such as an OBJ's mtllib):
/// only regular files, each read whole when first opened (assimp opens the mesh twice: to
/// recognise it, then to read it), at most kMaxMeshFiles of them and kMaxMeshBytes in all, and
/// at most kMaxMeshOpens opens (an OBJ may name its material library again and again). A FIFO
/// or device would block or never end; it is refused, and the refusal kept for the message.
/// (DefaultIOSystem opens with fopen, which blocks on a FIFO, even in Exists.)
class BoundedFiles final : public Assimp::DefaultIOSystem {
 public:
  bool Exists(const char* file) const override {
    struct stat st {};
    return ::stat(file, &st) == 0;
  }
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (mode == nullptr || std::strpbrk(mode, "wa+") != nullptr) return refuse(file, "is written");
    if (++opens_ > kMaxMeshOpens) {
      return refuse(file, "is opened once too often (a mesh may open files " +
                              std::to_string(kMaxMeshOpens) + " times)");
    }
    if (const auto it = read_.find(file); it != read_.end()) return new BytesStream(it->second);
    struct stat st {};
    if (::stat(file, &st) != 0) return nullptr;  // missing: assimp says so, or goes without
    if (!S_ISREG(st.st_mode)) return refuse(file, "is not a regular file");
    if (read_.size() >= static_cast<std::size_t>(kMaxMeshFiles)) {
      return refuse(file, "is one file too many (a mesh may read at most " +
                              std::to_string(kMaxMeshFiles) + ")");
    }
    auto bytes = std::make_shared<std::string>();
    const std::string problem = read_regular_file(file, kMaxMeshBytes - bytes_read_, *bytes);
    if (!problem.empty()) return refuse(file, problem);
    bytes_read_ += bytes->size();
    read_.emplace(file, bytes);
    return new BytesStream(std::move(bytes));
  }
  void Close(Assimp::IOStream* stream) override { delete stream; }

  /// The first refusal, `'FILE' is not a regular file`, or "".
  const std::string& refusal() const { return refusal_; }

 private:
  Assimp::IOStream* refuse(const char* file, const std::string& why) {
    if (refusal_.empty()) refusal_ = "'" + std::string(file) + "' " + why;
    return nullptr;
  }

  std::string refusal_;
  std::map<std::string, std::shared_ptr<const std::string>> read_;
  int opens_ = 0;
  std::uintmax_t bytes_read_ = 0;
};

/// Deepest element nesting of a COLLADA file (a scene's node tree with its wrappers; a
/// skeleton is a few dozen levels), most attributes on one of its elements, most elements.
constexpr int kMaxColladaDepth = 256;
constexpr int kMaxColladaAttributes = 64;
constexpr std::size_t kMaxColladaElements = 2000000;

std::string mesh_count_limit(const std::string& what, std::size_t max) {
  return "more than " + std::to_string(max) + " " + what + " (the most a mesh may hold)";
}

/// Appends the meshes of every node below `root`, placed by the nodes' transforms and scaled,
/// walking the tree without recursion (a file may nest nodes deeply). Refuses a mesh index or
/// a face index out of range, and more vertices or triangles than the maxima in all (a node
/// may instance a mesh many times).
void append_nodes(const std::string& path, const aiScene& scene, const std::array<double, 3>& scale,
                  TriangleMesh& out) {
  std::vector<std::pair<const aiNode*, aiMatrix4x4>> pending{{scene.mRootNode, aiMatrix4x4()}};
  std::size_t nodes = 0;
  while (!pending.empty()) {
    const auto [node, parent] = pending.back();
    pending.pop_back();
    if (++nodes > kMaxMeshNodes)
      throw InputError::in_file(path, mesh_count_limit("nodes", kMaxMeshNodes));
    const aiMatrix4x4 transform = parent * node->mTransformation;
    for (unsigned m = 0; m < node->mNumMeshes; ++m) {
      if (node->mMeshes[m] >= scene.mNumMeshes)
        throw InputError::in_file(path, "a node names a mesh the file does not hold");
      const aiMesh& mesh = *scene.mMeshes[node->mMeshes[m]];
      if (out.vertices_m.size() + mesh.mNumVertices > kMaxMeshVertices)
        throw InputError::in_file(path, mesh_count_limit("vertices", kMaxMeshVertices));
      const std::size_t base = out.vertices_m.size();
      for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
        const aiVector3D p = transform * mesh.mVertices[v];
        const std::array<double, 3> q = {p.x * scale[0], p.y * scale[1], p.z * scale[2]};
        for (const double c : q) {
          if (!std::isfinite(c))
            throw InputError::in_file(path, "a vertex is not finite (after scaling and placing)");
          if (!(std::abs(c) <= io::kMaxAbsCoordinateM)) {
            throw InputError::in_file(path, "a vertex is farther than " +
                                                number_text(io::kMaxAbsCoordinateM) +
                                                " m from the origin (after scaling and placing)");
          }
        }
        out.vertices_m.push_back(q);
      }
      for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace& face = mesh.mFaces[f];
        if (face.mNumIndices != 3) continue;  // points and lines carry no surface
        if (out.triangles.size() >= kMaxMeshTriangles)
          throw InputError::in_file(path, mesh_count_limit("triangles", kMaxMeshTriangles));
        std::array<int, 3> t{};
        for (int k = 0; k < 3; ++k) {
          if (face.mIndices[k] >= mesh.mNumVertices)
            throw InputError::in_file(path, "a face names a vertex the mesh does not hold");
          t[k] = static_cast<int>(base + face.mIndices[k]);
        }
        out.triangles.push_back(t);
      }
    }
    if (node->mNumChildren > 0 && node->mChildren == nullptr) continue;
    for (unsigned c = node->mNumChildren; c-- > 0;)
      if (node->mChildren[c] != nullptr) pending.emplace_back(node->mChildren[c], transform);
  }
}

/// The lower-case extension of `path` (".obj"), or "".
std::string extension_of(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& ch : e) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return e;
}

}  // namespace

void require_mesh_scale(const std::string& file, const std::string& owner,
                        const std::array<double, 3>& scale) {
  for (const double s : scale) {
    if (!(std::isfinite(s) && s > 0.0)) {
      throw InputError::in_file(file, (owner.empty() ? "" : owner + ": ") + "mesh scale " +
                                          number_text(scale[0]) + " " + number_text(scale[1]) +
                                          " " + number_text(scale[2]) +
                                          " must be finite and positive");
    }
  }
}

TriangleMesh load_mesh(const std::string& path, const std::array<double, 3>& scale) {
  require_mesh_scale(path, "", scale);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError::in_file(path, "mesh file not found");
  const std::string ext = extension_of(path);
  if (ext != ".obj" && ext != ".stl" && ext != ".dae") {
    throw InputError::in_file(path, "mesh format '" + ext +
                                        "' is not supported (OBJ, STL or COLLADA: .obj, .stl, "
                                        ".dae)");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxMeshBytes) {
    throw InputError::in_file(path, "mesh file is larger than " +
                                        std::to_string(kMaxMeshBytes >> 20) +
                                        " MiB (the most a mesh may hold)");
  }
  std::string bytes;
  const std::string problem = read_regular_file(path.c_str(), kMaxMeshBytes, bytes);
  if (!problem.empty()) throw InputError::in_file(path, "cannot read mesh: it " + problem);
  const std::string cache = mesh_cache::folder();
  const std::string key = mesh_cache::key(std::string_view(bytes.data(), bytes.size()), scale);
  if (std::optional<TriangleMesh> cached = mesh_cache::find(cache, key, path)) return *cached;
  if (ext == ".dae") {
    // assimp's COLLADA reader recurses once per nested element (100 000 levels crash it).
    std::size_t elements = 0;
    xml_scan::scan_elements(path, std::string_view(bytes.data(), bytes.size()), kMaxColladaDepth,
                            kMaxColladaAttributes, [&](std::string_view, long line) {
                              if (++elements > kMaxColladaElements) {
                                throw InputError::at_line(
                                    path, line,
                                    mesh_count_limit("XML elements", kMaxColladaElements));
                              }
                            });
  }
  Assimp::Importer importer;
  auto* files = new BoundedFiles;  // owned by the importer
  importer.SetIOHandler(files);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!files->refusal().empty())
    throw InputError::in_file(path, "cannot read mesh: " + files->refusal());
  if (scene == nullptr || scene->mRootNode == nullptr)
    throw InputError::in_file(path, std::string("cannot read mesh: ") + importer.GetErrorString());
  TriangleMesh mesh;
  mesh.source = path;
  append_nodes(path, *scene, scale, mesh);
  if (mesh.triangles.empty()) throw InputError::in_file(path, "mesh holds no triangles");
  mesh_cache::store(cache, key, mesh);
  return mesh;
}

}  // namespace foresight
