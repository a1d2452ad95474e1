#pragma once
/// \file A tracked rigid body mapped onto the arena floor frame W (x, y in the floor, z up, origin
/// at the arena centre; see core/pose.hpp).
#include <cstddef>
#include <string>
#include <vector>

#include "foresight/core/pose.hpp"
#include "foresight/export.hpp"
#include "foresight/track/motive_csv.hpp"

namespace foresight {

/// Which Motive axis points up, away from the floor.
enum class UpAxis {
  y,  ///< Motive's default: floor x = X, floor y = -Z, yaw about +Y
  z,  ///< floor x = X, floor y = Y, yaw about +Z
};

/// Parses `y` or `z` (either case); throws InputError otherwise.
FORESIGHT_API UpAxis parse_up_axis(const std::string& text);

/// A rigid body's trajectory on the arena floor: one entry per frame (same length vectors).
struct FORESIGHT_API FloorTrack {
  std::vector<double> t_s;
  std::vector<Pose2> pose;  ///< meaningful only where valid[i]
  std::vector<bool> valid;

  std::size_t size() const { return t_s.size(); }
  /// Number of valid frames.
  std::size_t valid_count() const;
};

/// Maps a tracked body onto the floor. Position: up = Y gives x = X, y = -Z; up = Z gives
/// x = X, y = Y (the height is dropped). Heading: the body's forward axis (its local +x) is
/// rotated by the quaternion and projected onto the floor, theta = atan2 of that projection,
/// wrapped to (-pi, pi]; so a rotation by angle a about the up axis gives theta = a. A frame
/// that was untracked, or whose forward axis points within about 6 degrees of vertical (heading
/// undefined), is invalid in the result.
FORESIGHT_API FloorTrack to_floor_track(const TrackedBody& body, UpAxis up);

/// The floor pose of one sample by the mapping of to_floor_track; false (and a zero pose) when
/// the sample is invalid there.
FORESIGHT_API bool floor_pose(const TrackedSample& sample, UpAxis up, Pose2& pose);

}  // namespace foresight
