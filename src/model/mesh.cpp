// Mesh loading: the only file that sees assimp.
#include "foresight/model/mesh.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <filesystem>

#include "foresight/core/error.hpp"

namespace foresight {
namespace {

void append_node(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                 const std::array<double, 3>& scale, TriangleMesh& out) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int base = static_cast<int>(out.vertices_m.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = transform * mesh.mVertices[v];
      out.vertices_m.push_back({p.x * scale[0], p.y * scale[1], p.z * scale[2]});
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      out.triangles.push_back({base + static_cast<int>(face.mIndices[0]),
                               base + static_cast<int>(face.mIndices[1]),
                               base + static_cast<int>(face.mIndices[2])});
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    append_node(scene, *node.mChildren[c], transform, scale, out);
}

}  // namespace

TriangleMesh load_mesh(const std::string& path, const std::array<double, 3>& scale) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError::in_file(path, "mesh file not found");
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr)
    throw InputError::in_file(path, std::string("cannot read mesh: ") + importer.GetErrorString());
  TriangleMesh mesh;
  mesh.source = path;
  append_node(*scene, *scene->mRootNode, aiMatrix4x4(), scale, mesh);
  if (mesh.triangles.empty()) throw InputError::in_file(path, "mesh holds no triangles");
  return mesh;
}

}  // namespace foresight
