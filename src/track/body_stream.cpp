// The frames of every rigid body in a stream (see foresight/track/body_stream.hpp).
#include "foresight/track/body_stream.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "foresight/core/error.hpp"
#include "foresight/track/motive_csv.hpp"
#include "foresight/track/pose_csv.hpp"
#include "foresight/track/track_format.hpp"
#include "foresight/track/tracked_pose.hpp"
#include "io/csv_reader.hpp"
#include "io/file_checks.hpp"
#include "track/motive_frame_reader.hpp"
#include "track/pose_csv_frame_reader.hpp"
#include "track/stream_of_bodies.hpp"

namespace foresight {
namespace {

constexpr std::size_t kFrameLineFields = 5;
/// Longest body name in a frame line.
constexpr std::size_t kMaxBodyNameBytes = 256;

void require_distinct(const std::vector<std::string>& bodies) {
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (bodies[i].empty()) throw InputError("--body: a body name is empty");
    if (has_control_character(bodies[i]))
      throw InputError("--body: '" + bodies[i] + "' holds a control character");
    for (std::size_t j = 0; j < i; ++j)
      if (bodies[j] == bodies[i]) throw InputError("--body: '" + bodies[i] + "' is named twice");
  }
}

class StreamOfBodies final : public BodyStream {
 public:
  StreamOfBodies(io::CsvReader&& in, const BodyStreamOptions& options)
      : options_(options), source_(in.path()) {
    require_distinct(options_.bodies);
    try {
      open(std::move(in));
    } catch (const InputError&) {
      // Stopped (a signal) before the format or its header was read: an ended stream of the
      // bodies asked for, not a bad one (the input ended because it was told to).
      if (!stopped()) throw;
      format_ = "none";
      ended_ = true;
      names_.clear();
      last_t_s_.clear();
      for (const std::string& b : options_.bodies) add_body(b);
    }
  }

 private:
  /// Tells the format of `in` and reads its header.
  void open(io::CsvReader&& in) {
    const TrackFormat format = track_format(in.peek(kTrackFormatBytes));
    if (format == TrackFormat::frames) {
      format_ = "frames";
      lines_ = std::make_unique<io::CsvReader>(std::move(in));
      std::vector<std::string> header;
      lines_->next(header);
      if (io::joined(header) != kFrameLinesHeader) {
        throw InputError::at_line(
            source_, lines_->line(),
            "header is '" + io::joined(header) + "', expected '" + kFrameLinesHeader + "'");
      }
      for (const std::string& b : options_.bodies) add_body(b);
    } else if (format == TrackFormat::poses) {
      format_ = "poses";
      poses_ = std::make_unique<track::PoseCsvFrameReader>(std::move(in), options_.live);
      add_body(options_.bodies.size() == 1 ? options_.bodies[0] : "robot");
    } else if (format == TrackFormat::motive) {
      format_ = "motive";
      motive_ = std::make_unique<track::MotiveFrameReader>(std::move(in), options_.live);
      const MotiveTake& take = motive_->take();
      for (std::size_t h = 0; h < take.bodies.size(); ++h) {
        if (options_.bodies.empty()) motive_bodies_.emplace_back(h, add_body(take.bodies[h].name));
      }
      for (const std::string& name : options_.bodies) {
        const TrackedBody& b = find_body(take, name);
        motive_bodies_.emplace_back(std::size_t(&b - take.bodies.data()), add_body(name));
      }
    } else {
      throw InputError::at_line(source_, 1,
                                "not a stream of tracked frames: expected a Motive CSV export "
                                "('Format Version...'), a pose CSV ('" +
                                    std::string(kPoseCsvHeader) + "') or frame lines ('" +
                                    kFrameLinesHeader + "')");
    }
  }

 public:
  bool next(std::vector<BodyFrame>& frames) override {
    frames_ = &frames;
    frames.clear();
    if (ended_ || !read_row()) {
      ended_ = true;
      return false;
    }
    return true;
  }

  const std::vector<std::string>& bodies() const override { return names_; }
  double clock_s() const override { return clock_s_; }
  const std::string& source() const override { return source_; }
  const std::string& format() const override { return format_; }
  const BodyStreamProblems& problems() const override { return problems_; }

 private:
  std::size_t add_body(const std::string& name) {
    names_.push_back(name);
    last_t_s_.push_back(-HUGE_VAL);
    return names_.size() - 1;
  }

  const io::CsvReader& input() const {
    return lines_ ? *lines_ : poses_ ? poses_->input() : motive_->input();
  }

  /// Whether the followed input was told to stop.
  bool stopped() const {
    return options_.follow && options_.follow->stop != nullptr &&
           options_.follow->stop->load(std::memory_order_relaxed);
  }

  void report(const std::string& message) const {
    if (options_.on_problem) options_.on_problem(message);
  }

  /// Reads one data row into *frames_; false at the end. Live, a bad row is reported and skipped,
  /// up to kMaxBadLinesInARow in a row.
  bool read_row() {
    for (;;) {
      try {
        if (!read_one_row()) {
          finish();
          return false;
        }
        bad_in_a_row_ = 0;
        return true;
      } catch (const InputError& e) {
        if (!options_.live) throw;
        ++problems_.bad_lines;
        if (++bad_in_a_row_ >= kMaxBadLinesInARow) {
          throw InputError(std::string(e.what()) + " (" + std::to_string(kMaxBadLinesInARow) +
                           " bad lines in a row: the stream is given up)");
        }
        report(std::string(e.what()) + " (line skipped)");
      }
    }
  }

  bool read_one_row() {
    clock_before_row_ = clock_s_;
    clocked_before_row_ = clocked_;
    row_previous_t_s_.clear();
    if (motive_) {
      if (!motive_->next(samples_)) return false;
      if (!samples_.empty()) advance_clock(samples_.front().t_s);
      for (const auto& [h, b] : motive_bodies_) {
        Pose2 tracked;
        if (floor_pose(samples_[h], options_.up, tracked)) add_frame(samples_[h].t_s, b, tracked);
      }
      return true;
    }
    if (poses_) {
      TimedPose p;
      if (!poses_->next(p)) return false;
      advance_clock(p.t_s);
      p.pose.theta_rad = wrap_angle(p.pose.theta_rad);
      add_frame(p.t_s, 0, p.pose);
      return true;
    }
    if (!lines_->next(fields_)) return false;
    if (io::is_blank_line(fields_)) return true;
    if (fields_.size() != kFrameLineFields) {
      throw InputError::at_line(source_, lines_->line(),
                                "row has " + std::to_string(fields_.size()) +
                                    " fields, expected 5 (" + kFrameLinesHeader + ")");
    }
    const double t_s = lines_->number(fields_[0], "t_s");
    const std::string name = io::trimmed(fields_[1]);
    Pose2 tracked{lines_->number(fields_[2], "x_m"), lines_->number(fields_[3], "y_m"),
                  lines_->number(fields_[4], "heading_rad")};
    if (name.empty() || name.size() > kMaxBodyNameBytes)
      throw InputError::at_line(source_, lines_->line(), "body name empty or over 256 bytes");
    if (has_control_character(name)) {
      throw InputError::at_line(source_, lines_->line(),
                                "body name '" + name + "' holds a control character");
    }
    io::require_floor_position(*lines_, tracked.x_m, tracked.y_m);
    advance_clock(t_s);
    const auto known = std::find(names_.begin(), names_.end(), name);
    if (known == names_.end() && !options_.bodies.empty()) {
      ++problems_.skipped_bodies;
      return true;
    }
    if (known == names_.end() && names_.size() >= kMaxStreamBodies) {
      throw InputError::at_line(source_, lines_->line(),
                                "a body beyond the " + std::to_string(kMaxStreamBodies) +
                                    " a stream may hold: '" + name + "'");
    }
    const std::size_t b =
        known == names_.end() ? add_body(name) : std::size_t(known - names_.begin());
    tracked.theta_rad = wrap_angle(tracked.theta_rad);
    add_frame(t_s, b, tracked);
    return true;
  }

  /// The clock starts at the first row's time (which may be before 0) and never goes back.
  void advance_clock(double t_s) {
    clock_s_ = clocked_ ? std::max(clock_s_, t_s) : t_s;
    clocked_ = true;
  }

  /// A tracked pivot pose of body `b`: moved to the robot centre and kept, unless it is not
  /// after the body's previous frame.
  void add_frame(double t_s, std::size_t b, const Pose2& tracked) {
    if (!(t_s > last_t_s_[b])) {
      const std::string message =
          source_ + ":" + std::to_string(input().line()) + ": body '" + names_[b] +
          "': frame at t = " + number_text(t_s) +
          " s is not after its previous one (t = " + number_text(last_t_s_[b]) + " s)";
      drop(message);
      return;
    }
    row_previous_t_s_.emplace_back(b, last_t_s_[b]);
    last_t_s_[b] = t_s;
    frames_->push_back({t_s, b, robot_pose_from_pivot(tracked, options_.pivot)});
  }

  /// A frame refused (`message` says which and why): live, counted and reported as dropped;
  /// else thrown.
  void drop(const std::string& message) {
    if (!options_.live) throw InputError(message);
    ++problems_.dropped_frames;
    report(message + ": dropped");
  }

 public:
  void drop_frame(const BodyFrame& frame, const std::string& why) override {
    // A refused frame moves neither the clock nor its body's time.
    clock_s_ = clock_before_row_;
    clocked_ = clocked_before_row_;
    for (const auto& [b, t_s] : row_previous_t_s_)
      if (b == frame.body) last_t_s_[b] = t_s;
    drop(source_ + ":" + std::to_string(input().line()) + ": body '" + names_[frame.body] +
         "': " + why);
  }

 private:
  /// The end of the input: live, an unfinished last line is reported; else the checks of a
  /// file's end.
  void finish() {
    const std::size_t unfinished = input().dropped_unfinished_bytes();
    if (options_.live) {
      if (unfinished > 0) {
        ++problems_.bad_lines;
        report(source_ + ":" + std::to_string(input().line() + 1) +
               ": the stream ended inside a line (" + std::to_string(unfinished) +
               " bytes without a line break, not read)");
      }
      return;
    }
    if (lines_) lines_->require_final_line_break();
    if (poses_) poses_->require_final_line_break();
  }

  BodyStreamOptions options_;
  std::string source_;
  std::string format_;
  std::unique_ptr<io::CsvReader> lines_;
  std::unique_ptr<track::PoseCsvFrameReader> poses_;
  std::unique_ptr<track::MotiveFrameReader> motive_;
  std::vector<std::pair<std::size_t, std::size_t>> motive_bodies_;  // header index, ours
  std::vector<TrackedSample> samples_;
  std::vector<std::string> fields_;
  std::vector<std::string> names_;
  std::vector<double> last_t_s_;
  std::vector<BodyFrame>* frames_ = nullptr;  // where the row being read puts its frames
  double clock_s_ = 0.0;
  bool clocked_ = false;           // a row has set clock_s_
  double clock_before_row_ = 0.0;  // clock_s_ and clocked_ before the row read last
  bool clocked_before_row_ = false;
  std::vector<std::pair<std::size_t, double>> row_previous_t_s_;  // body, time before the row
  long bad_in_a_row_ = 0;
  bool ended_ = false;
  BodyStreamProblems problems_;
};

}  // namespace

std::unique_ptr<BodyStream> open_body_stream(const std::string& path,
                                             const BodyStreamOptions& options) {
  return track::open_body_stream(io::CsvReader(path, options.follow), options);
}

namespace track {

std::unique_ptr<BodyStream> open_body_stream(io::CsvReader&& in, const BodyStreamOptions& options) {
  return std::make_unique<StreamOfBodies>(std::move(in), options);
}

}  // namespace track

}  // namespace foresight
