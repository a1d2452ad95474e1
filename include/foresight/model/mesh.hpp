#pragma once
/// \file A triangle mesh as plain data (metres, in the frame of the link that owns it).
#include <array>
#include <string>
#include <vector>

namespace foresight {

/// Vertices and triangles of one mesh, already scaled to metres and placed in its link's frame.
struct TriangleMesh {
  std::string source;  ///< the file it was loaded from
  std::vector<std::array<double, 3>> vertices_m;
  std::vector<std::array<int, 3>> triangles;  ///< indices into vertices_m
};

/// Loads every mesh of a file through assimp and merges them, scaling each vertex by `scale`.
/// Throws InputError naming `path` when the file is missing, unreadable or holds no triangles.
TriangleMesh load_mesh(const std::string& path, const std::array<double, 3>& scale);

}  // namespace foresight
