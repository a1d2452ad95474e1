#pragma once
// The arena's static geometry built once for Bullet and shared read-only by every rollout and
// thread: the wall panels and obstacles as triangle meshes (btBvhTriangleMeshShape: Bullet's
// exact ray-triangle test behind a quantized BVH), each with its surface's reflectance, plus the
// collision shapes the rigid-body world needs (the floor plane, box and cylinder primitives for
// primitive obstacles). Bodies collide with each wall panel whole (Bullet's BVH finds the
// triangles near the robot; a world of many small static objects makes every step's solver and
// island bookkeeping visit them all). For rays the walls are cut by azimuth into small chunks
// (scenery_impl.hpp): a ray visits only the chunks its azimuths cross, and within a chunk gives
// Bullet's ray-triangle test only the triangles its horizontal line can meet, in the order the
// chunk's BVH would. No Bullet type shows in this header.
//
// Thread safety, verified in Bullet 3.24's sources: btBvhTriangleMeshShape::performRaycast keeps
// all its state on the stack (a local node callback; btQuantizedBvh::reportRayOverlappingNodex
// and the stackless tree walks are const), and btTriangleRaycastCallback is ours, one per cast.
// btCollisionWorld::rayTest is NOT used: it goes through btDbvtBroadphase::rayTest, whose
// traversal stack is a member shared by all callers unless Bullet is built with BT_THREADSAFE,
// which Debian's libbullet 3.24 is not (its btGetCurrentThreadIndex is a plain static, not
// thread-local). So casts walk our objects ourselves, each behind a bounding-box test.
#include <array>
#include <cmath>
#include <memory>
#include <string>

#include "core/rigid_transform.hpp"
#include "foresight/model/arena.hpp"
#include "foresight/sensor/ir_ray_model.hpp"
#include "rollout/ray_caster.hpp"

namespace foresight {

class Scenery final : public RayCaster {
 public:
  /// Builds the walls and obstacles of `arena`. Each surface takes its reflectance from
  /// `ray_model` (all 1 when it is null: the lookup model ignores surfaces); throws InputError
  /// naming `calibration_source` for a surface without one. Rays are cast against the wall
  /// triangles that can face a ray starting in `origins`: for a panel that is a closed solid
  /// wound outwards, a ray from outside it meets it first on such a face, so the others (the
  /// wall's back, and its top for sensors below it) are left out of the rays' search; a panel
  /// that is not closed keeps all its triangles.
  Scenery(const Arena& arena, const IrRayModel* ray_model, const std::string& calibration_source,
          const RayOrigins& origins = {});
  ~Scenery();
  Scenery(const Scenery&) = delete;
  Scenery& operator=(const Scenery&) = delete;

  /// RayCaster::cast and cast_fan against the meshes, with Bullet's ray-triangle test.
  RayHit cast(const Vec3& from_m, const Vec3& direction, double length_m,
              bool walls_only = false) const override;
  void cast_fan(const Vec3& from_m, const Vec3* directions, int count, double length_m,
                RayHit* hits) const override;

  /// The nearest any wall point comes to the arena's vertical axis (horizontally).
  double wall_clearance_m() const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace foresight
