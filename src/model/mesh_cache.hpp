#pragma once
// What loading a mesh produced, kept between runs: assimp's OBJ reader alone costs some 50 ms a
// file here (it sets up a 16 MiB buffer), most of a prediction's start-up. An entry is keyed by
// the mesh file's bytes and the scale, holds the loaded vertices and triangles exactly (so a
// cached mesh has the bits of a loaded one) and a checksum of them, and is checked when read:
// an entry that is not a regular file, whose size is not the one its counts give, whose
// checksum fails or that is foreign is ignored, the mesh loaded again and the entry replaced.
// Internal to the library.
//
// Where: FORESIGHT_CACHE_DIR when set ("off": no cache), else $XDG_CACHE_HOME/foresight, else
// $HOME/.cache/foresight. A cache that cannot be read or written is not used; nothing fails
// because of it.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "foresight/model/mesh.hpp"

namespace foresight::mesh_cache {

/// The cache's folder, or "" when there is none.
std::string folder();

/// The key of a mesh whose file holds `bytes`, loaded with `scale`.
std::string key(std::string_view bytes, const std::array<double, 3>& scale);

/// The checksum an entry stored under `key` holds of its body (the vertices and triangles as
/// stored): an entry copied to another key is not taken for that key's mesh.
std::uint64_t entry_checksum(const std::string& key, std::string_view body);

/// The mesh stored under `key` in `dir`, if there is a sound entry (its source set to `path`).
std::optional<TriangleMesh> find(const std::string& dir, const std::string& key,
                                 const std::string& path);

/// Stores `mesh` under `key` in `dir` (written to a temporary, then renamed: a reader never
/// sees half an entry). Errors are ignored.
void store(const std::string& dir, const std::string& key, const TriangleMesh& mesh);

}  // namespace foresight::mesh_cache
