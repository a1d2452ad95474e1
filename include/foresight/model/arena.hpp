#pragma once
/// \file The arena: a wall made of named surfaces, and optional obstacles, read from a URDF.
#include <array>
#include <string>
#include <vector>

#include "foresight/export.hpp"
#include "foresight/model/mesh.hpp"

namespace foresight {

/// A part of the circular wall made of one surface material, between two azimuths
/// (counter-clockwise from +x at the arena centre, from `from_rad` to `to_rad`, to > from).
struct WallPanel {
  std::string surface;  ///< material name, e.g. "arena_wall", "grey_panel"
  double from_rad = 0.0;
  double to_rad = 0.0;
  TriangleMesh mesh;  ///< in the arena frame
};

/// The geometry of an obstacle, as its URDF collision element gives it.
enum class ObstacleShape {
  box,       ///< a box centred on its frame, edges along the frame's axes
  cylinder,  ///< a cylinder centred on its frame, axis along the frame's z
  mesh,      ///< a triangle mesh (static: used as given, not as its convex hull)
};

/// A static obstacle inside the arena: a box, a cylinder or a mesh with one surface material.
struct FORESIGHT_API Obstacle {
  std::string name;     ///< the URDF link it came from
  std::string surface;  ///< the material of its visual, e.g. "arena_wall"
  ObstacleShape shape = ObstacleShape::box;
  std::array<double, 3> box_size_m{};  ///< box: full edge lengths along the frame's x, y, z
  double cylinder_radius_m = 0.0;      ///< cylinder: radius
  double cylinder_length_m = 0.0;      ///< cylinder: length along the frame's z
  /// X_WO, the obstacle's frame in the arena frame: origin, and rotation as a row-major
  /// matrix whose columns are the frame's axes expressed in W.
  std::array<double, 3> position_m{};
  std::array<std::array<double, 3>, 3> rotation{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  /// Its surface in the arena frame: the loaded mesh, or the primitive's surface as triangles
  /// (a box exactly; a cylinder as a prism whose faces lie within 10 micrometres of it).
  TriangleMesh mesh;

  /// Whether the obstacle stands upright: a box turned only about the vertical, or a cylinder
  /// whose axis is vertical (within 1e-9), so that its footprint does not depend on height.
  bool upright() const;
};

/// Immutable description of the arena (frame W: origin at the centre, z up). The floor is the
/// plane z = 0 of W.
struct FORESIGHT_API Arena {
  std::string source;
  double radius_m = 0.0;       ///< inner radius of the wall
  double wall_height_m = 0.0;  ///< height of the wall's top above the floor
  std::vector<WallPanel> panels;
  std::vector<Obstacle> obstacles;  ///< in file order (urdfdom's link order: by name)

  /// The surface of the wall at azimuth `azimuth_rad` (any value; wrapped). The panel listed
  /// last wins where panels overlap; "" if no panel covers it.
  const std::string& surface_at(double azimuth_rad) const;
};

/// Reads an arena from a URDF. Every link with collision geometry is part of the scenery, and
/// names its surface through its visual material:
/// - a link with a mesh collision is a wall panel, unless its name begins with `obstacle`;
/// - a link with a box or cylinder collision, or a mesh link named `obstacle...`, is an
///   obstacle (one per collision element).
/// The inner radius is the smallest horizontal distance of any wall vertex from the origin.
/// Throws InputError for a malformed URDF, a missing or empty mesh, a wall or obstacle without
/// a material, an obstacle of another geometry (sphere) or of non-positive size, or no wall;
/// for a URDF or mesh beyond its bounds (src/model/urdf_limits.hpp, load_mesh), and for more
/// than kMaxMeshTriangles triangles in all the arena's meshes and obstacle surfaces.
FORESIGHT_API Arena load_arena(const std::string& urdf_path);

/// The surface of a box of full edge lengths `size_m` centred on its frame, as 12 triangles
/// with outward winding, in that frame.
FORESIGHT_API TriangleMesh box_surface(const std::array<double, 3>& size_m);

/// The surface of a cylinder (axis along z, centred on its frame) as a prism with closed caps,
/// with enough sides that every face lies within `tolerance_m` of the true surface (at least
/// 16 sides), in its frame.
FORESIGHT_API TriangleMesh cylinder_surface(double radius_m, double length_m, double tolerance_m);

}  // namespace foresight
