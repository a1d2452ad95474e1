#pragma once
/// \file Motion-capture tracking exports (OptiTrack Motive CSV) and their mapping onto the arena
/// floor frame W (x, y in the floor, z up, origin at the arena centre; see pose.hpp).
#include <cstddef>
#include <string>
#include <vector>

#include "foresight/pose.hpp"

namespace foresight {

/// One exported frame of one rigid body, in Motive's own axes, lengths already in metres.
struct TrackedSample {
  long frame = 0;      ///< Motive frame number (a take may start mid-way, e.g. at 72210)
  double t_s = 0.0;    ///< `Time (Seconds)` of the frame
  bool valid = false;  ///< false: the body was not tracked in this frame (empty cells)
  double x_m = 0.0;    ///< position; 0 when !valid
  double y_m = 0.0;
  double z_m = 0.0;
  double qx = 0.0;  ///< unit orientation quaternion (X, Y, Z, W) of the body in Motive's axes;
  double qy = 0.0;  ///< identity when !valid
  double qz = 0.0;
  double qw = 1.0;
};

/// One rigid body of a take: one sample per exported frame, in file order (strictly increasing
/// time).
struct TrackedBody {
  std::string name;  ///< from the `Name` row
  std::string id;    ///< from the `ID` row (often a GUID); "" when the file has no ID row
  std::vector<TrackedSample> samples;

  /// Number of frames in which the body was tracked.
  std::size_t valid_count() const;
};

/// A whole Motive CSV export: every rigid body it holds (markers are left out).
struct MotiveTake {
  std::string source_file;          ///< the path it was read from, for messages
  std::string take_name;            ///< `Take Name`; "" when absent
  double export_frame_rate_hz = 0;  ///< `Export Frame Rate`; 0 when absent
  long name_row_line = 0;           ///< line of the `Name` row, for messages about body names
  std::vector<TrackedBody> bodies;  ///< in the order of their first column
};

/// Which Motive axis points up, away from the floor.
enum class UpAxis {
  Y,  ///< Motive's default: floor x = X, floor y = -Z, yaw about +Y
  Z,  ///< floor x = X, floor y = Y, yaw about +Z
};

/// Parses `y` or `z` (either case); throws InputError otherwise.
UpAxis parse_up_axis(const std::string& text);

/// Reads an OptiTrack Motive CSV export (Format Version 1.2x). The header rows are read up to
/// the `Frame` row (not counted): the `Format Version` row of settings, then the `Type`, `Name`
/// and optional `ID` rows, and the row just above `Frame` that groups each body's columns
/// (Rotation, Position, Mean Marker Error...). Only `Rigid Body` columns are kept; markers and
/// other column types are ignored. `Length Units` Meters or Millimeters (converted to metres;
/// absent means Meters, Motive's default); other units are refused. Rotations must be
/// quaternions (X, Y, Z, W); Euler rotation types are refused. A body with all its pose cells
/// empty in a frame is untracked there (valid = false). Trailing empty fields are allowed.
/// Throws InputError `file:line: what` for: an empty, binary or truncated file (a last row cut
/// short or without its line break), no `Frame` row, no rigid body, short rows, non-numeric or
/// NaN text in a numeric cell, a body only partly tracked in a frame, frame numbers or times
/// that do not strictly increase, coordinates beyond 1000 m, or a quaternion far from unit
/// length.
MotiveTake read_motive_csv(const std::string& path);

/// The body named `name` in `take`; throws InputError at the take's `Name` row, listing the
/// bodies the file holds, when there is none.
const TrackedBody& find_body(const MotiveTake& take, const std::string& name);
/// Refused: the result would refer into a temporary take. Keep the take in a variable.
const TrackedBody& find_body(MotiveTake&& take, const std::string& name) = delete;

/// A rigid body's trajectory on the arena floor: one entry per frame (same length vectors).
struct FloorTrack {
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
FloorTrack to_floor_track(const TrackedBody& body, UpAxis up);

/// The floor pose of one sample by the mapping of to_floor_track; false (and a zero pose) when
/// the sample is invalid there.
bool floor_pose(const TrackedSample& sample, UpAxis up, Pose2& pose);

}  // namespace foresight
