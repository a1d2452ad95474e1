#pragma once
/// \file Tracked pose to robot pose: the motion-capture pivot moved to the robot centre, and the
/// robot's pose at any time of a run, interpolated across dropped frames.
///
/// The tracking system follows a pivot fixed in the robot frame B at p_B = (px, py) (from the
/// calibration, TrackingCalibration). A tracked floor pose (x_t, y_t, theta) therefore puts the
/// robot centre at
///     x = x_t - (cos(theta) px - sin(theta) py),   y = y_t - (sin(theta) px + cos(theta) py),
/// with the same heading theta.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "foresight/core/pose.hpp"
#include "foresight/model/calibration.hpp"
#include "foresight/track/floor_track.hpp"
#include "foresight/track/pose_csv.hpp"

namespace foresight {

/// The robot centre's trajectory over a run: the tracked frames only (dropped frames are absent),
/// times strictly increasing, on the run clock of the file.
struct RobotTrack {
  std::string source;       ///< the file it was read from, for messages
  std::vector<double> t_s;  ///< time of each tracked frame
  std::vector<Pose2> pose;  ///< robot centre pose X_WB at t_s[i], heading in (-pi, pi]

  std::size_t size() const { return t_s.size(); }
};

/// A tracked run with the onset of its fault (unset: a healthy run), on the run's clock: what
/// detection, ROC and the spread's calibration are measured on.
struct LabelledTrack {
  RobotTrack track;
  std::optional<double> onset_s;
};

/// The robot centre for a tracked pivot pose (the equation in the file comment).
Pose2 robot_pose_from_pivot(const Pose2& tracked_pivot, const TrackingCalibration& pivot);

/// The pose the tracking system sees (its pivot's position, the robot's heading) for a robot
/// centre pose: the inverse of robot_pose_from_pivot.
Pose2 pivot_pose_from_robot(const Pose2& robot, const TrackingCalibration& pivot);

/// The robot track of the valid frames of `floor`, each moved from the pivot to the centre.
RobotTrack robot_track(const FloorTrack& floor, const TrackingCalibration& pivot,
                       const std::string& source);
/// The robot track of a pose CSV's rows, each moved from the pivot to the centre.
RobotTrack robot_track(const std::vector<TimedPose>& poses, const TrackingCalibration& pivot,
                       const std::string& source);

/// Reads a tracked run. A file whose first line starts with `t_s,` is a pose CSV
/// (pose_csv.hpp; `body` and `up` are ignored); anything else is read as a Motive CSV export
/// (motive_csv.hpp, floor_track.hpp), of which body `body` is taken. Throws InputError
/// `file[:line]: what` for any bad file (see the readers), for an empty `body` with a Motive file
/// (the message lists the bodies), for a body that is not in the file, and for a body tracked in
/// fewer than two frames.
RobotTrack load_robot_track(const std::string& path, const std::string& body, UpAxis up,
                            const TrackingCalibration& pivot);

/// The pose of a track at one time, or why there is none.
struct PoseAtTime {
  bool available = false;
  Pose2 pose;          ///< meaningful when available
  std::string reason;  ///< when !available: why, in words with the times in seconds
};

/// The robot pose at time `t_s`. At a tracked frame it is that frame's pose; between two
/// consecutive tracked frames a and b (dropped frames between them) it is interpolated
/// linearly in position and along the shorter arc in heading, provided t_b - t_a <=
/// max_gap_s (so a gap of up to max_gap_s is bridged). Unavailable before the first frame,
/// after the last, and inside a longer gap. Times within 1 microsecond of a frame count as the
/// frame (exports round times to the microsecond).
PoseAtTime pose_at(const RobotTrack& track, double t_s, double max_gap_s);

/// The one check of a longest gap bridged (pose_at's max_gap_s), for every setting that takes
/// one (detect, repeats, the spread and motion fits and evaluations): throws FieldError
/// (max_gap_s) unless it is a finite number >= 0 of seconds.
void require_max_gap(double max_gap_s);

}  // namespace foresight
