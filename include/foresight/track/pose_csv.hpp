#pragma once
/// \file The plain pose CSV: `t_s,x_m,y_m,theta_rad`, one floor pose (arena frame W, see
/// pose.hpp) per row, time strictly increasing. The interchange format between `track` and the
/// verbs that read a trajectory.
#include <string>
#include <vector>

#include "foresight/core/pose.hpp"
#include "foresight/export.hpp"
#include "foresight/track/floor_track.hpp"

namespace foresight {

/// The header line of a pose CSV.
inline constexpr const char* kPoseCsvHeader = "t_s,x_m,y_m,theta_rad";

/// A pose at a time.
struct TimedPose {
  double t_s = 0.0;
  Pose2 pose;
};

/// Reads a pose CSV. The header must be exactly `t_s,x_m,y_m,theta_rad`; every row holds four
/// finite numbers; blank lines are skipped; a file with only the header gives no poses.
/// Throws InputError `file:line: what` for an empty or binary file, a wrong header, a row with
/// another number of fields, non-numeric or NaN text, time that does not strictly increase,
/// or a coordinate beyond 1000 m.
FORESIGHT_API std::vector<TimedPose> read_pose_csv(const std::string& path);

/// The pose CSV text (header and one row per pose, each ending in `\n`) of `poses`. Numbers are
/// written in the shortest form that reads back to the same double.
FORESIGHT_API std::string format_pose_csv(const std::vector<TimedPose>& poses);

/// The pose CSV text of the valid frames of `track`: invalid (untracked) frames are skipped,
/// not written as empty fields, so every row of the result is a complete pose.
FORESIGHT_API std::string format_pose_csv(const FloorTrack& track);

}  // namespace foresight
