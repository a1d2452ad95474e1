#pragma once
/// \file A tracked run read frame by frame: the robot centre's pose at each tracked frame, in
/// time order, without holding the run in memory (hour-long exports hold hundreds of thousands
/// of frames of every body).
#include <memory>
#include <string>

#include "foresight/core/pose.hpp"
#include "foresight/export.hpp"
#include "foresight/model/calibration.hpp"
#include "foresight/track/floor_track.hpp"
#include "foresight/track/tracked_pose.hpp"

namespace foresight {

/// The tracked frames of one run, one at a time.
class FORESIGHT_API TrackStream {
 public:
  virtual ~TrackStream() = default;
  /// The next tracked frame (time strictly after the previous one; robot centre pose, heading in
  /// (-pi, pi]). Returns false at the end of the run. Throws InputError `file[:line]: what`
  /// where the file is bad, which may be after many good frames.
  virtual bool next(double& t_s, Pose2& pose) = 0;
  /// Fraction of the input consumed so far, in [0, 1], for progress reports.
  virtual double fraction_read() const = 0;
  /// The file (or other source) the frames come from, for messages.
  virtual const std::string& source() const = 0;
};

/// Opens a tracked run for reading frame by frame, with the rules and checks of
/// load_robot_track (tracked_pose.hpp): the format is told by the first line (a Motive export, a
/// pose CSV, or frame lines: body_stream.hpp), body `body` of a Motive export or frame lines is
/// taken (a missing or unknown body is refused at once, from the header), each
/// tracked pivot pose is moved to the robot centre. At the end, a run with fewer than two
/// tracked frames or without a final line break is refused.
FORESIGHT_API std::unique_ptr<TrackStream> open_track_stream(const std::string& path,
                                                             const std::string& body, UpAxis up,
                                                             const TrackingCalibration& pivot);

/// The frames of a track in memory, as a stream (the track must outlive it).
FORESIGHT_API std::unique_ptr<TrackStream> stream_of(const RobotTrack& track);

}  // namespace foresight
