// Tracked pose to robot pose (see foresight/track/tracked_pose.hpp).
#include "foresight/track/tracked_pose.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "foresight/core/checks.hpp"
#include "foresight/core/error.hpp"
#include "foresight/track/floor_track.hpp"
#include "foresight/track/track_stream.hpp"

namespace foresight {
namespace {

/// Frames closer than this to a requested time count as that time (exports round to 1 us).
constexpr double kTimeToleranceS = 1e-6;

std::string seconds(double t_s) {
  std::ostringstream s;
  s.precision(6);
  s << t_s << " s";
  return s.str();
}

}  // namespace

Pose2 robot_pose_from_pivot(const Pose2& tracked, const TrackingCalibration& pivot) {
  const double c = std::cos(tracked.theta_rad), s = std::sin(tracked.theta_rad);
  return {tracked.x_m - (c * pivot.pivot_x_m - s * pivot.pivot_y_m),
          tracked.y_m - (s * pivot.pivot_x_m + c * pivot.pivot_y_m), tracked.theta_rad};
}

Pose2 pivot_pose_from_robot(const Pose2& robot, const TrackingCalibration& pivot) {
  const double c = std::cos(robot.theta_rad), s = std::sin(robot.theta_rad);
  return {robot.x_m + c * pivot.pivot_x_m - s * pivot.pivot_y_m,
          robot.y_m + s * pivot.pivot_x_m + c * pivot.pivot_y_m, robot.theta_rad};
}

RobotTrack robot_track(const FloorTrack& floor, const TrackingCalibration& pivot,
                       const std::string& source) {
  RobotTrack track;
  track.source = source;
  track.t_s.reserve(floor.valid_count());
  track.pose.reserve(floor.valid_count());
  for (std::size_t i = 0; i < floor.size(); ++i) {
    if (!floor.valid[i]) continue;
    track.t_s.push_back(floor.t_s[i]);
    track.pose.push_back(robot_pose_from_pivot(floor.pose[i], pivot));
  }
  return track;
}

RobotTrack robot_track(const std::vector<TimedPose>& poses, const TrackingCalibration& pivot,
                       const std::string& source) {
  RobotTrack track;
  track.source = source;
  track.t_s.reserve(poses.size());
  track.pose.reserve(poses.size());
  for (const TimedPose& p : poses) {
    Pose2 tracked = p.pose;
    tracked.theta_rad = wrap_angle(tracked.theta_rad);
    track.t_s.push_back(p.t_s);
    track.pose.push_back(robot_pose_from_pivot(tracked, pivot));
  }
  return track;
}

RobotTrack load_robot_track(const std::string& path, const std::string& body, UpAxis up,
                            const TrackingCalibration& pivot) {
  const std::unique_ptr<TrackStream> stream = open_track_stream(path, body, up, pivot);
  RobotTrack track;
  track.source = path;
  double t_s = 0.0;
  Pose2 pose;
  while (stream->next(t_s, pose)) {
    track.t_s.push_back(t_s);
    track.pose.push_back(pose);
  }
  return track;
}

PoseAtTime pose_at(const RobotTrack& track, double t_s, double max_gap_s) {
  PoseAtTime out;
  if (track.size() == 0) {
    out.reason = "the track holds no frames";
    return out;
  }
  const std::vector<double>& t = track.t_s;
  if (t_s < t.front() - kTimeToleranceS) {
    out.reason = "before the first tracked frame (" + seconds(t.front()) + ")";
    return out;
  }
  if (t_s > t.back() + kTimeToleranceS) {
    out.reason = "after the last tracked frame (" + seconds(t.back()) + ")";
    return out;
  }
  // b: the first frame at or after t_s (within the tolerance); a: the one before it.
  const auto it = std::lower_bound(t.begin(), t.end(), t_s - kTimeToleranceS);
  const std::size_t b = static_cast<std::size_t>(it - t.begin());
  if (b < t.size() && std::abs(t[b] - t_s) <= kTimeToleranceS) {
    out.available = true;
    out.pose = track.pose[b];
    return out;
  }
  const std::size_t a = b - 1;  // b > 0 since t_s lies after the first frame
  const double gap = t[b] - t[a];
  if (gap > max_gap_s) {
    out.reason = "not tracked from " + seconds(t[a]) + " to " + seconds(t[b]) + " (a gap of " +
                 seconds(gap) + ", longer than the " + seconds(max_gap_s) +
                 " bridged by interpolation)";
    return out;
  }
  const double u = (t_s - t[a]) / gap;
  const Pose2& pa = track.pose[a];
  const Pose2& pb = track.pose[b];
  out.available = true;
  out.pose.x_m = pa.x_m + u * (pb.x_m - pa.x_m);
  out.pose.y_m = pa.y_m + u * (pb.y_m - pa.y_m);
  out.pose.theta_rad = wrap_angle(pa.theta_rad + u * wrap_angle(pb.theta_rad - pa.theta_rad));
  return out;
}

void require_max_gap(double max_gap_s) {
  require_non_negative("max_gap_s", max_gap_s, " of seconds");
}

}  // namespace foresight
