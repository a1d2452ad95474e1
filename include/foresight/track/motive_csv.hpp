#pragma once
/// \file Motion-capture tracking exports (OptiTrack Motive CSV): every rigid body of a take, in
/// Motive's own axes (floor_track.hpp maps them onto the arena floor).
#include <cstddef>
#include <string>
#include <vector>

#include "foresight/export.hpp"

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
  /// Motive's `Mean Marker Error` (m), which format_motive_csv writes; read_motive_csv does not
  /// read it (0).
  double mean_marker_error_m = 0.0;
};

/// One rigid body of a take: one sample per exported frame, in file order (strictly increasing
/// time).
struct FORESIGHT_API TrackedBody {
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
FORESIGHT_API MotiveTake read_motive_csv(const std::string& path);

/// The body named `name` in `take`; throws InputError at the take's `Name` row, listing the
/// bodies the file holds, when there is none.
FORESIGHT_API const TrackedBody& find_body(const MotiveTake& take, const std::string& name);
/// Refused: the result would refer into a temporary take. Keep the take in a variable.
const TrackedBody& find_body(MotiveTake&& take, const std::string& name) = delete;

/// The text of `take` as Motive exports it (Format Version 1.23, the layout of the recorded
/// runs: the settings row with `Take Name` and `Export Frame Rate` from the take, Meters and
/// Quaternion, a blank row, the Type, Name and (when the first body has an ID) ID rows, the row
/// grouping each body's Rotation X Y Z W, Position X Y Z and Mean Marker Error columns, the
/// Frame row, then one row a frame with six decimals, a body's eight cells empty where it is not
/// valid), which read_motive_csv reads back. Every body must have the same frames (numbers and
/// times) as the first; throws InputError otherwise, for no body or frame, frames or times (to
/// the microsecond) that do not increase, a name or ID with a comma, quote or line break, or a
/// value that is not finite or beyond 1000.
FORESIGHT_API std::string format_motive_csv(
    const MotiveTake& take, const std::string& capture_start_time = "2000-01-01 12.00.00.000 PM");

}  // namespace foresight
