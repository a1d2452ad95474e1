#pragma once
// What the IR rays of a robot of a swarm see: the scenery (walls, obstacles) and every other
// robot's shell, a vertical cylinder of radius kEpuckShellRadiusM (sensor/epuck_shell.hpp, the
// geometry the shell's reflectance was calibrated on) about the robot's centre, from the floor
// up to the body's height, with the calibrated reflectance of surface `epuck_shell`. A robot's
// rays never see its own shell.
//
// A ray o + t d (d a unit vector, maybe tilted: rigid-body motion) meets the cylinder where its
// horizontal projection meets the circle (sensor/ray_circle.hpp): with d_h = |(d_x, d_y)| > 0 and
// the circle met at horizontal distance s along the unit horizontal direction d / d_h,
//     t = s / d_h,   cos(incidence) = d_h cos(alpha_h)
// (the shell's normal is horizontal; alpha_h the incidence angle in the floor plane), and the hit
// counts when o_z + t d_z lies on the shell (0 .. height) and t is within the ray's length. The
// nearest of the scenery's hit and the shells' wins (the scenery's on a tie).
//
// One per rollout: the rollout moves the shells (move) and says whose rays are cast
// (set_reader) before each robot reads its sensors. Not for sharing between threads.
#include <vector>

#include "rollout/ray_caster.hpp"

namespace foresight {

class RobotShells final : public RayCaster {
 public:
  /// `robots` shells (all at the origin until moved) seen through `scenery`, which must outlive
  /// this; `height_m` the shell's top above the floor, `reflectance` the shell's.
  RobotShells(const RayCaster& scenery, int robots, double height_m, double reflectance);

  /// Puts robot `robot`'s shell centre at (x_m, y_m) in W.
  void move(int robot, double x_m, double y_m) { centres_[robot] = {x_m, y_m}; }
  /// The robot whose rays are cast next (its own shell is not seen); -1: none.
  void set_reader(int robot) { reader_ = robot; }

  /// The scenery's cast, or the nearer hit on another robot's shell.
  RayHit cast(const Vec3& from_m, const Vec3& direction, double length_m,
              bool walls_only = false) const override;
  /// The scenery's fan, each ray's hit replaced by a nearer one on another robot's shell.
  void cast_fan(const Vec3& from_m, const Vec3* directions, int count, double length_m,
                RayHit* hits) const override;

 private:
  /// Replaces `hit` by the nearest hit on the shells in near_ (set by gather_near).
  void nearer_shell(const Vec3& from_m, const Vec3& direction, double length_m, RayHit& hit) const;
  /// The shells (other than the reader's) that a ray from `from_m` of `length_m` can reach.
  void gather_near(const Vec3& from_m, double length_m) const;

  const RayCaster& scenery_;
  double height_m_, reflectance_;
  std::vector<std::array<double, 2>> centres_;
  int reader_ = -1;
  mutable std::vector<int> near_;  // scratch of gather_near (reserved: casts do not allocate)
};

}  // namespace foresight
