#pragma once
// What IR sensors cast their rays into: the arena's walls and obstacles, each surface with its
// reflectance. Two implementations: the planar scenery (rollout/planar_scenery.hpp), the arena
// as the kinematic models see it, for the horizontal rays of planar motion; and Bullet's
// (sim/bullet/scenery.hpp), the meshes themselves, for rays of any direction. Both are
// immutable once built and read from any thread.
#include <cmath>
#include <string>

#include "core/rigid_transform.hpp"
#include "foresight/model/arena.hpp"
#include "foresight/sensor/ir_ray_model.hpp"

namespace foresight {

/// Where rays may start (the sensors' mounting points, wherever the robot can be): inside the
/// walls, between these heights.
struct RayOrigins {
  double z_min_m = 0.0;
  double z_max_m = INFINITY;
  /// false: cast against every triangle (only to test that culling changes nothing)
  bool cull = true;
};

class RayCaster {
 public:
  virtual ~RayCaster() = default;

  /// The nearest surface along the segment from `from_m` in unit direction `direction` up to
  /// `length_m`: distance, cos of the incidence angle (from the hit triangle's normal) and the
  /// surface's reflectance; hit = false when there is none. `walls_only` ignores obstacles.
  virtual RayHit cast(const Vec3& from_m, const Vec3& direction, double length_m,
                      bool walls_only = false) const = 0;

  /// `count` casts from `from_m` along the unit `directions`, each up to `length_m`, into
  /// `hits`: the same as `count` calls of cast(), with what the rays share done once (Bullet's
  /// answers a fan that can reach nothing without casting it).
  virtual void cast_fan(const Vec3& from_m, const Vec3* directions, int count, double length_m,
                        RayHit* hits) const = 0;
};

/// The reflectance of `surface` (of `what`, e.g. "wall 'arena_wall'", in `arena_source`) in
/// `ray_model`; 1 when `ray_model` is null (the lookup model ignores surfaces). Throws
/// InputError naming `calibration_source` when the model has none for it.
double surface_reflectance(const IrRayModel* ray_model, const std::string& surface,
                           const std::string& what, const std::string& arena_source,
                           const std::string& calibration_source);

/// A pseudo-azimuth of (x, y) in [0, 4): a monotonic function of the azimuth (0 on +x, 1 on +y,
/// 2 on -x, 3 on -y) without trigonometry, that turns by 2 when the azimuth turns by pi.
inline double pseudo_azimuth(double x, double y) {
  if (x == 0.0 && y == 0.0) return 0.0;
  if (y >= 0.0) return x >= 0.0 ? y / (x + y) : 1.0 - x / (y - x);
  return x < 0.0 ? 2.0 - y / (-x - y) : 3.0 + x / (x - y);
}

/// Wraps a pseudo-azimuth difference into [-2, 2).
inline double wrap_pseudo(double d) { return d - 4.0 * std::floor((d + 2.0) / 4.0); }

}  // namespace foresight
