#pragma once
/// \file The tracked frames of every rigid body in a stream, as they arrive: what live detection
/// reads (a tracking bridge's pipe, a FIFO, a file a recorder is still writing).
///
/// Three formats, told by the first line:
/// - an OptiTrack Motive CSV export (motive_csv.hpp): every rigid body of its header;
/// - the plain pose CSV (pose_csv.hpp, header `t_s,x_m,y_m,theta_rad`): one body;
/// - frame lines, what a bridge from a tracking system's network stream writes most easily:
///   the header `t_s,body,x_m,y_m,heading_rad`, then one line per frame of one body, with the
///   rigid body's floor pose (metres, radians; like the pose CSV, the tracked pivot, which the
///   calibration moves to the robot centre). Bodies interleave in any order; at most
///   kMaxStreamBodies distinct names.
/// Each body's frames must come in time order: a frame not after the body's previous one (late,
/// duplicated, out of order) is dropped, which leaves a gap the detector treats as any gap.
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "foresight/core/pose.hpp"
#include "foresight/io/follow.hpp"
#include "foresight/model/calibration.hpp"
#include "foresight/track/floor_track.hpp"

namespace foresight {

/// The header line of the frame-lines format.
inline constexpr const char* kFrameLinesHeader = "t_s,body,x_m,y_m,heading_rad";
/// Most distinct bodies a frame-lines stream may name (a frame of a further one is a bad line).
inline constexpr std::size_t kMaxStreamBodies = 64;
/// Bad lines in a row after which a live stream is refused (one bad line is reported and
/// skipped: a stream is not a file).
inline constexpr long kMaxBadLinesInARow = 100;

/// One tracked frame of one body.
struct BodyFrame {
  double t_s = 0.0;
  std::size_t body = 0;  ///< index into BodyStream::bodies()
  Pose2 pose;            ///< the robot centre's pose, heading in (-pi, pi]
};

/// How a stream is read.
struct BodyStreamOptions {
  /// The bodies to give (others are skipped); empty: every body. For a pose CSV, its one body's
  /// name when exactly one is given, else "robot".
  std::vector<std::string> bodies;
  UpAxis up = UpAxis::y;
  TrackingCalibration pivot;
  /// Follow the input as it is written (see follow.hpp); unset: read to its end.
  std::optional<FollowInput> follow;
  /// Live: a bad data line, a dropped frame and an unfinished last line are reported to
  /// `on_problem` (`file:line: what`) and skipped, and only kMaxBadLinesInARow bad lines in a
  /// row refuse the stream. Not live: the first of them throws InputError, as in a file.
  bool live = false;
  std::function<void(const std::string& message)> on_problem;
};

/// Counts of what a live stream skipped.
struct BodyStreamProblems {
  long bad_lines = 0;       ///< lines that could not be read, and unfinished last lines
  long dropped_frames = 0;  ///< frames not after their body's previous frame, or drop_frame()d
  long skipped_bodies = 0;  ///< frames of bodies not asked for (frame lines only)
};

class BodyStream {
 public:
  virtual ~BodyStream() = default;
  /// Reads the next data row into `frames`: its tracked frames of asked-for bodies (none when
  /// they are all untracked or it is a blank or skipped line; one per body of a Motive row).
  /// False at the end of the input. Throws InputError `file:line: what` for bad lines (see
  /// BodyStreamOptions::live).
  virtual bool next(std::vector<BodyFrame>& frames) = 0;
  /// The bodies known so far: a Motive export's asked-for bodies from the start, a pose CSV's
  /// one body, a frame-lines stream's as they first appear. Indices never change.
  virtual const std::vector<std::string>& bodies() const = 0;
  /// The time of the latest data row read (any body, tracked or not): the stream's clock, by
  /// which a body that sends nothing is found lost. 0 before the first row; the first row's
  /// time (before 0 too) once it is read, and never less after.
  virtual double clock_s() const = 0;
  /// Refuses `frame`, of the row next() gave last, for reason `why` (`frame at t = ... s is
  /// ...`): live, it counts as a dropped frame and is reported (`file:line: body 'NAME': why:
  /// dropped`); not live, throws InputError with that message.
  virtual void drop_frame(const BodyFrame& frame, const std::string& why) = 0;
  /// "stdin" or the path.
  virtual const std::string& source() const = 0;
  /// "motive", "poses" or "frames"; "none" for a followed input stopped before its format and
  /// header were read (it then gives no frames and only the bodies asked for).
  virtual const std::string& format() const = 0;
  virtual const BodyStreamProblems& problems() const = 0;
};

/// Opens `path` ("-": standard input) as a stream of body frames. Throws InputError naming the
/// file (and line) for an input that cannot be read, a header of none of the formats, a body
/// asked for twice, or a Motive export without an asked-for body.
std::unique_ptr<BodyStream> open_body_stream(const std::string& path,
                                             const BodyStreamOptions& options);

}  // namespace foresight
