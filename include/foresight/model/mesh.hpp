#pragma once
/// \file A triangle mesh as plain data (metres, in the frame of the link that owns it).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "foresight/export.hpp"

namespace foresight {

/// Vertices and triangles of one mesh, already scaled to metres and placed in its link's frame.
struct TriangleMesh {
  std::string source;  ///< the file it was loaded from
  std::vector<std::array<double, 3>> vertices_m;
  std::vector<std::array<int, 3>> triangles;  ///< indices into vertices_m
};

/// Largest mesh file, and most bytes read for one mesh in all (the file and what it names,
/// such as an OBJ's material library): 32 MiB, a few hundred thousand triangles as text.
inline constexpr std::uintmax_t kMaxMeshBytes = std::uintmax_t{32} << 20;
/// Most files read for one mesh (the mesh and the files it names), and most times they are
/// opened (a material library may be named again and again).
inline constexpr int kMaxMeshFiles = 16;
inline constexpr int kMaxMeshOpens = 64;
/// Most vertices and triangles of one mesh, and nodes of its scene (a million triangles is
/// ten times a detailed scan of a robot; the e-puck's body has a few hundred).
inline constexpr std::size_t kMaxMeshVertices = 1000000;
inline constexpr std::size_t kMaxMeshTriangles = 1000000;
inline constexpr std::size_t kMaxMeshNodes = 100000;

/// Throws InputError `file: owner: mesh scale ... must be finite and positive` (without
/// `owner: ` when it is empty) unless each of the three factors is finite and positive.
FORESIGHT_API void require_mesh_scale(const std::string& file, const std::string& owner,
                                      const std::array<double, 3>& scale);

/// Loads every mesh of a file through assimp and merges them, scaling each vertex by `scale`.
/// Reads OBJ, STL and COLLADA (.obj, .stl, .dae), and only regular files: a file the mesh
/// names (an OBJ's mtllib) that is a FIFO or device is refused, not waited for. Throws
/// InputError naming `path` when the scale is not finite and positive, when the file is
/// missing, unreadable, of another format, beyond the maxima above or holds no triangles, and
/// when a vertex is not finite or farther than 1 km from the origin after scaling.
FORESIGHT_API TriangleMesh load_mesh(const std::string& path, const std::array<double, 3>& scale);

}  // namespace foresight
