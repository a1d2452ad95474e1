#pragma once
/// \file The arena: a circular wall made of named surfaces, read from a URDF.
#include <string>
#include <vector>

#include "foresight/mesh.hpp"

namespace foresight {

/// A part of the circular wall made of one surface material, between two azimuths
/// (counter-clockwise from +x at the arena centre, from `from_rad` to `to_rad`, to > from).
struct WallPanel {
  std::string surface;  ///< material name, e.g. "arena_wall", "grey_panel"
  double from_rad = 0.0;
  double to_rad = 0.0;
  TriangleMesh mesh;  ///< in the arena frame
};

/// Immutable description of the arena (frame W: origin at the centre, z up).
struct Arena {
  std::string source;
  double radius_m = 0.0;       ///< inner radius of the wall
  double wall_height_m = 0.0;  ///< height of the wall's top above the floor
  std::vector<WallPanel> panels;

  /// The surface of the wall at azimuth `azimuth_rad` (any value; wrapped). The panel listed
  /// last wins where panels overlap; "" if no panel covers it.
  const std::string& surface_at(double azimuth_rad) const;
};

/// Reads an arena from a URDF: every link with a mesh collision is a wall panel whose surface is
/// the name of its visual material. The inner radius is the smallest horizontal distance of any
/// wall vertex from the origin. Throws InputError for a malformed URDF, a missing or empty mesh, a
/// wall link without a material, or no wall at all.
Arena load_arena(const std::string& urdf_path);

}  // namespace foresight
