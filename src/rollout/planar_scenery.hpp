#pragma once
// The arena as the kinematic models see it, for rays that stay in a horizontal plane: those of
// planar motion, cast from the sensors' mounting heights.
//
// - The wall is the circle the kinematic models move in (radius arena.radius_m, up to
//   arena.wall_height_m; require_circular_wall holds the mesh within 0.1 mm of it): a ray meets
//   it where it leaves the circle, at the incidence of the circle's normal there, on the
//   surface of the panel at that azimuth (Arena::surface_at). One square root a ray.
// - Obstacles (upright boxes and cylinders, or any mesh) are their triangles cut by the plane of
//   each sensor height once, when the scenery is built: a horizontal ray at height z meets a
//   triangle exactly where it meets the triangle's cut, a segment that keeps its triangle's unit
//   normal (for the incidence) and its surface's reflectance. A ray tries an obstacle's segments
//   only when it passes within the obstacle's bounding circle.
// A test compares both with Bullet's ray casts against the meshes (sim/bullet/scenery.hpp):
// obstacles to rounding, the wall within the mesh's distance from its circle.
#include <string>
#include <vector>

#include "foresight/model/arena.hpp"
#include "foresight/sensor/ir_ray_model.hpp"
#include "rollout/ray_caster.hpp"

namespace foresight {

class PlanarScenery final : public RayCaster {
 public:
  /// The wall circle of `arena` and its obstacles cut at each of `heights_m` (the heights rays
  /// are cast from), with reflectances from `ray_model` (surface_reflectance: all 1 when null).
  PlanarScenery(const Arena& arena, const IrRayModel* ray_model,
                const std::string& calibration_source, const std::vector<double>& heights_m);

  /// RayCaster::cast for a horizontal `direction` from one of the heights, inside the wall
  /// circle; throws std::logic_error for another ray (a program error: only planar motion
  /// builds this).
  RayHit cast(const Vec3& from_m, const Vec3& direction, double length_m,
              bool walls_only = false) const override;
  void cast_fan(const Vec3& from_m, const Vec3* directions, int count, double length_m,
                RayHit* hits) const override;

  /// A triangle's cut by a horizontal plane.
  struct Segment {
    double ax_m, ay_m, ex_m, ey_m;  ///< from (ax, ay) along (ex, ey) to the other end
    double nx, ny;                  ///< horizontal part of the triangle's unit normal
    double reflectance;
  };

 private:
  /// The obstacles' cuts at one height.
  struct Slice {
    double z_m = 0.0;
    bool wall = true;  ///< the height is on the wall (not above it)
    std::vector<Segment> segments;
    /// Per obstacle: its segments' range in `segments` and a bounding circle.
    struct Bound {
      int first, count;
      double cx_m, cy_m, radius_m;
    };
    std::vector<Bound> bounds;
  };
  /// A wall panel: the surface from pseudo-azimuth `from` over `span` (all round when full).
  struct Panel {
    double from, span;
    bool full;
    double reflectance;
  };
  const Slice& slice_at(double z_m) const;
  /// Sets `hit` to the wall circle's along the ray from p in direction d (c = |p|^2 - R^2) if it
  /// lies before `length_m`; returns whether it does.
  bool wall_hit(double px_m, double py_m, double dx, double dy, double c_m2, double length_m,
                RayHit& hit) const;
  /// Sets `hit` to the nearest obstacle segment before it (or before `length_m`).
  static void obstacle_hit(const Slice& slice, double px_m, double py_m, double dx, double dy,
                           double length_m, RayHit& hit);
  double wall_reflectance(double x_m, double y_m) const;

  double radius_m_;
  std::vector<Panel> panels_;  ///< in the arena's order: the last that covers an azimuth wins
  std::vector<Slice> slices_;
};

}  // namespace foresight
