#include "rollout/robot_shells.hpp"

#include <cmath>

#include "sensor/epuck_shell.hpp"
#include "sensor/ray_circle.hpp"

namespace foresight {

RobotShells::RobotShells(const RayCaster& scenery, int robots, double height_m, double reflectance)
    : scenery_(scenery),
      height_m_(height_m),
      reflectance_(reflectance),
      centres_(static_cast<std::size_t>(robots), std::array<double, 2>{0.0, 0.0}) {
  near_.reserve(centres_.size());
}

void RobotShells::gather_near(const Vec3& from_m, double length_m) const {
  near_.clear();
  const double reach = length_m + kEpuckShellRadiusM;
  for (std::size_t j = 0; j < centres_.size(); ++j) {
    if (static_cast<int>(j) == reader_) continue;
    const double dx = centres_[j][0] - from_m[0], dy = centres_[j][1] - from_m[1];
    if (dx * dx + dy * dy <= reach * reach) near_.push_back(static_cast<int>(j));
  }
}

void RobotShells::nearer_shell(const Vec3& from_m, const Vec3& direction, double length_m,
                               RayHit& hit) const {
  const double d_h = std::hypot(direction[0], direction[1]);
  if (!(d_h > 1e-9)) return;  // a vertical ray runs along the shells
  const double ux = direction[0] / d_h, uy = direction[1] / d_h;
  for (int j : near_) {
    const auto h = ray_circle::hit(from_m[0], from_m[1], ux, uy, centres_[j][0], centres_[j][1],
                                   kEpuckShellRadiusM);
    if (!h.hit) continue;
    const double t = h.distance_m / d_h;
    const double z = from_m[2] + t * direction[2];
    if (t > length_m || z < 0.0 || z > height_m_) continue;
    if (hit.hit && !(t < hit.distance_m)) continue;
    hit.hit = true;
    hit.distance_m = t;
    hit.cos_incidence = d_h * h.cos_incidence;
    hit.reflectance = reflectance_;
  }
}

RayHit RobotShells::cast(const Vec3& from_m, const Vec3& direction, double length_m,
                         bool walls_only) const {
  RayHit hit = scenery_.cast(from_m, direction, length_m, walls_only);
  if (walls_only) return hit;
  gather_near(from_m, length_m);
  nearer_shell(from_m, direction, length_m, hit);
  return hit;
}

void RobotShells::cast_fan(const Vec3& from_m, const Vec3* directions, int count, double length_m,
                           RayHit* hits) const {
  scenery_.cast_fan(from_m, directions, count, length_m, hits);
  gather_near(from_m, length_m);
  if (near_.empty()) return;
  for (int j = 0; j < count; ++j) nearer_shell(from_m, directions[j], length_m, hits[j]);
}

}  // namespace foresight
