#pragma once
// A rigid transform as plain data (no Bullet, no Eigen): X_AB maps points of frame B into A.
#include <array>
#include <cmath>

#include "foresight/core/pose.hpp"

namespace foresight {

using Vec3 = std::array<double, 3>;

struct RigidTransform {
  std::array<Vec3, 3> rotation{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};  ///< row-major R_AB
  Vec3 origin_m{};                                                  ///< B's origin in A

  /// The planar pose as a transform: rotation by theta about z, origin (x, y, 0).
  static RigidTransform planar(const Pose2& pose) {
    RigidTransform t;
    const double c = std::cos(pose.theta_rad), s = std::sin(pose.theta_rad);
    t.rotation = {{{c, -s, 0.0}, {s, c, 0.0}, {0.0, 0.0, 1.0}}};
    t.origin_m = {pose.x_m, pose.y_m, 0.0};
    return t;
  }
  /// R v.
  Vec3 rotate(const Vec3& v) const {
    Vec3 out;
    for (int r = 0; r < 3; ++r)
      out[r] = rotation[r][0] * v[0] + rotation[r][1] * v[1] + rotation[r][2] * v[2];
    return out;
  }
  /// R v + origin.
  Vec3 apply(const Vec3& v) const {
    Vec3 out = rotate(v);
    for (int r = 0; r < 3; ++r) out[r] += origin_m[r];
    return out;
  }
};

}  // namespace foresight
