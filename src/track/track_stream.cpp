// Tracked runs read frame by frame (see foresight/track/track_stream.hpp).
#include "foresight/track/track_stream.hpp"

#include <fstream>
#include <string>
#include <vector>

#include "foresight/core/error.hpp"
#include "foresight/track/floor_track.hpp"
#include "track/body_stream.hpp"
#include "track/motive_frame_reader.hpp"
#include "track/pose_csv_frame_reader.hpp"
#include "track/stream_of_bodies.hpp"
#include "track/track_format.hpp"

namespace foresight {
namespace {

std::string body_names(const MotiveTake& take) {
  std::string names;
  for (const TrackedBody& b : take.bodies) names += (names.empty() ? "" : ", ") + b.name;
  return names;
}

class FileTrackStream final : public TrackStream {
 public:
  FileTrackStream(const std::string& path, const std::string& body, UpAxis up,
                  const TrackingCalibration& pivot)
      : path_(io::input_name(path)), up_(up), pivot_(pivot) {
    io::CsvReader in(path);
    // Told by a peek, not a second open: the input may be a pipe.
    const TrackFormat format = track_format(in.peek(kTrackFormatBytes));
    if (format == TrackFormat::frames) {  // frame lines: their one asked-for body
      BodyStreamOptions options;
      options.bodies = {body};
      options.up = up;
      options.pivot = pivot;
      bodies_ = track::open_body_stream(std::move(in), options);
      what_ = "body '" + body + "'";
      return;
    }
    if (format == TrackFormat::poses) {
      poses_ = std::make_unique<track::PoseCsvFrameReader>(std::move(in));
      what_ = "the file";
      return;
    }
    motive_ = std::make_unique<track::MotiveFrameReader>(std::move(in));
    const MotiveTake& take = motive_->take();
    if (body.empty()) {
      throw InputError::at_line(
          path_, take.name_row_line,
          "no rigid body named: choose one of the bodies " + body_names(take));
    }
    const TrackedBody& chosen = find_body(take, body);
    body_index_ = static_cast<std::size_t>(&chosen - take.bodies.data());
    what_ = "body '" + body + "'";
  }

  bool next(double& t_s, Pose2& pose) override {
    if (ended_) return false;
    if (bodies_) {
      while (given_ >= rows_.size()) {
        rows_.clear();
        given_ = 0;
        if (!bodies_->next(rows_)) return finish();
      }
      t_s = rows_[given_].t_s;
      pose = rows_[given_++].pose;
      ++frames_;
      return true;
    }
    Pose2 tracked;
    if (poses_) {
      TimedPose p;
      if (!poses_->next(p)) return finish();
      t_s = p.t_s;
      tracked = p.pose;
      tracked.theta_rad = wrap_angle(tracked.theta_rad);
    } else {
      for (;;) {
        if (!motive_->next(frame_)) return finish();
        if (floor_pose(frame_[body_index_], up_, tracked)) break;
      }
      t_s = frame_[body_index_].t_s;
    }
    pose = robot_pose_from_pivot(tracked, pivot_);
    ++frames_;
    return true;
  }

  double fraction_read() const override {
    if (ended_) return 1.0;
    if (bodies_) return 0.0;
    return poses_ ? poses_->fraction_read() : motive_->fraction_read();
  }

  const std::string& source() const override { return path_; }

 private:
  /// The end-of-run checks; returns false (the end) when they pass.
  bool finish() {
    // The pose CSV reader accepts a last row without its line break; a run cut short is not
    // accepted here, as for Motive exports (whose reader checks it).
    if (poses_) poses_->require_final_line_break();
    if (frames_ < 2) {
      throw InputError::in_file(path_, what_ + " holds " + std::to_string(frames_) +
                                           " tracked frame(s); a run needs at least two");
    }
    ended_ = true;
    return false;
  }

  std::string path_;
  UpAxis up_;
  TrackingCalibration pivot_;
  std::unique_ptr<track::PoseCsvFrameReader> poses_;
  std::unique_ptr<track::MotiveFrameReader> motive_;
  std::unique_ptr<BodyStream> bodies_;  // frame lines
  std::vector<BodyFrame> rows_;
  std::size_t given_ = 0;
  std::size_t body_index_ = 0;
  std::vector<TrackedSample> frame_;
  std::string what_;
  std::size_t frames_ = 0;
  bool ended_ = false;
};

class MemoryTrackStream final : public TrackStream {
 public:
  explicit MemoryTrackStream(const RobotTrack& track) : track_(track) {}

  bool next(double& t_s, Pose2& pose) override {
    if (next_ >= track_.size()) return false;
    t_s = track_.t_s[next_];
    pose = track_.pose[next_];
    ++next_;
    return true;
  }

  double fraction_read() const override {
    return track_.size() == 0 ? 1.0 : double(next_) / double(track_.size());
  }

  const std::string& source() const override { return track_.source; }

 private:
  const RobotTrack& track_;
  std::size_t next_ = 0;
};

}  // namespace

std::unique_ptr<TrackStream> open_track_stream(const std::string& path, const std::string& body,
                                               UpAxis up, const TrackingCalibration& pivot) {
  return std::make_unique<FileTrackStream>(path, body, up, pivot);
}

std::unique_ptr<TrackStream> stream_of(const RobotTrack& track) {
  return std::make_unique<MemoryTrackStream>(track);
}

}  // namespace foresight
