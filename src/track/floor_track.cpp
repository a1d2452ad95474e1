// Motive's axes onto the arena floor (see foresight/track/floor_track.hpp).
#include "foresight/track/floor_track.hpp"

#include <cmath>
#include <string>

#include "foresight/core/error.hpp"

namespace foresight {

std::size_t FloorTrack::valid_count() const {
  std::size_t n = 0;
  for (const bool v : valid) n += v ? 1 : 0;
  return n;
}

UpAxis parse_up_axis(const std::string& text) {
  if (text == "y" || text == "Y") return UpAxis::y;
  if (text == "z" || text == "Z") return UpAxis::z;
  throw InputError("up axis must be y or z, not '" + text + "'");
}

bool floor_pose(const TrackedSample& s, UpAxis up, Pose2& pose) {
  // A forward axis whose floor projection is shorter than this is too close to vertical.
  constexpr double kMinFloorProjection = 0.1;
  pose = Pose2{};
  if (!s.valid) return false;
  // The body's local +x axis rotated by the quaternion, in Motive's axes.
  const double fx = 1.0 - 2.0 * (s.qy * s.qy + s.qz * s.qz);
  const double fy = 2.0 * (s.qx * s.qy + s.qw * s.qz);
  const double fz = 2.0 * (s.qx * s.qz - s.qw * s.qy);
  const bool y_up = up == UpAxis::y;
  const double floor_fx = fx;
  const double floor_fy = y_up ? -fz : fy;
  if (std::hypot(floor_fx, floor_fy) < kMinFloorProjection) return false;
  pose.x_m = s.x_m;
  pose.y_m = y_up ? -s.z_m : s.y_m;
  pose.theta_rad = wrap_angle(std::atan2(floor_fy, floor_fx));
  return true;
}

FloorTrack to_floor_track(const TrackedBody& body, UpAxis up) {
  FloorTrack track;
  track.t_s.reserve(body.samples.size());
  track.pose.reserve(body.samples.size());
  track.valid.reserve(body.samples.size());
  for (const TrackedSample& s : body.samples) {
    Pose2 p;
    const bool valid = floor_pose(s, up, p);
    track.t_s.push_back(s.t_s);
    track.pose.push_back(p);
    track.valid.push_back(valid);
  }
  return track;
}

}  // namespace foresight
