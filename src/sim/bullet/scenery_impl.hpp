#pragma once
// Bullet types of the shared scenery (see scenery.hpp). Only src/sim/bullet/ includes this.
#include <btBulletCollisionCommon.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "sim/bullet/scenery.hpp"

namespace foresight {

/// Collision margin of static primitives (boxes, cylinders). Bullet's default (4 cm) is larger
/// than the e-puck's wheels; Bullet keeps a primitive's outer surface where it is and rounds
/// its edges by the margin, so this is the radius of those rounded edges.
inline constexpr double kPrimitiveMarginM = 0.0005;

/// One wall panel or obstacle.
struct SceneryObject {
  std::string name;  ///< "wall 'arena_wall'" or "obstacle 'box1'", for messages
  bool wall = false;
  double reflectance = 1.0;
  /// Its surface in W (owns the data) and that surface's BVH: for contacts unless primitive,
  /// for obstacles' rays; null in a ray chunk, whose triangles are in ray_triangles.
  std::unique_ptr<btTriangleMesh> triangles;
  std::unique_ptr<btBvhTriangleMeshShape> surface;
  std::unique_ptr<btCollisionShape> primitive;  ///< a box or cylinder obstacle's own shape
  btTransform primitive_pose;                   ///< X_W of the primitive's frame
  btVector3 aabb_min, aabb_max;                 ///< of the surface, in W
  double centre_x_m = 0.0, centre_y_m = 0.0, bound_radius_m = 0.0;  ///< horizontal bound
  /// A ray chunk's triangles: Scenery::Impl::ray_triangles[first_triangle ..
  /// first_triangle + triangle_count), in the order the chunk's BVH visited them when built.
  int first_triangle = 0, triangle_count = 0;

  /// The shape and pose the rigid-body world collides with.
  const btCollisionShape& contact_shape() const {
    return primitive ? *primitive : static_cast<const btCollisionShape&>(*surface);
  }
  btTransform contact_pose() const {
    return primitive ? primitive_pose : btTransform(btQuaternion(0, 0, 0, 1));
  }
};

/// For rays, the wall panels are cut into chunks by azimuth (of each triangle's centroid about
/// the arena axis; a trigonometry-free pseudo-azimuth), kWallBins to the turn: a ray only visits
/// the chunks its azimuths cross.
inline constexpr int kWallBins = 64;

/// A wall triangle as Bullet's ray-triangle test (btTriangleRaycastCallback::processTriangle)
/// takes it, with the horizontal footprint of the region where that test can report a hit.
/// The test accepts a point of the triangle's plane whose barycentric coordinates are all at
/// least -1e-4: the triangle scaled by 1 + 3e-4 about its centroid. The footprint is that of the
/// triangle scaled by 1 + 3e-3 (ten times more, for rounding), so a ray whose horizontal line
/// leaves all three footprint corners strictly on one side, or whose heights all lie below or
/// all above the scaled triangle's, cannot be reported by the test.
struct RayTriangle {
  btVector3 vertex[3];
  double footprint_x_m[3], footprint_y_m[3];
  double z_min_m, z_max_m;
};

struct Scenery::Impl {
  std::vector<SceneryObject> walls;        ///< each panel whole: what bodies collide with
  std::vector<SceneryObject> ray_walls;    ///< the chunks rays are cast against (see can_face)
  std::vector<RayTriangle> ray_triangles;  ///< the ray chunks' triangles, chunk after chunk
  std::array<std::vector<int>, kWallBins>
      wall_bins;              ///< ray chunks (indices into ray_walls) by bin
  double bin_overhang = 0.0;  ///< how far any chunk reaches beyond its bin, in pseudo-azimuth
  std::vector<SceneryObject> obstacles;
  double wall_clearance_m = 0.0;
  btStaticPlaneShape floor{btVector3(0, 0, 1), 0};  ///< the floor, z = 0 of W
};

}  // namespace foresight
