#pragma once
// Frame-by-frame readers of the tracking files, so that a long run need not be held in memory.
// The whole-file readers (read_motive_csv, read_pose_csv) are loops over these. Internal to the
// library.
#include <string>
#include <vector>

#include "foresight/pose_csv.hpp"
#include "foresight/tracking.hpp"
#include "io/csv_reader.hpp"

namespace foresight::track {

struct BodyColumns;

/// Reads an OptiTrack Motive CSV export one data row at a time, with every check that
/// read_motive_csv (tracking.hpp) documents; the header is read and checked by the constructor.
class MotiveFrameReader {
 public:
  explicit MotiveFrameReader(const std::string& path);
  ~MotiveFrameReader();
  MotiveFrameReader(const MotiveFrameReader&) = delete;
  MotiveFrameReader& operator=(const MotiveFrameReader&) = delete;

  /// The take's settings and bodies; the bodies hold no samples.
  const MotiveTake& take() const { return take_; }
  /// Reads the next data row: one sample per body of take(), in that order. Returns false at
  /// the end of the file, after the end-of-file checks (no data rows, a truncated last row).
  bool next(std::vector<TrackedSample>& frame);
  /// Fraction of the file's bytes read so far, in [0, 1].
  double fraction_read() const;

 private:
  io::CsvReader in_;
  MotiveTake take_;
  std::vector<BodyColumns> columns_;
  std::size_t width_ = 2;
  double metres_per_unit_ = 1.0;
  std::vector<std::string> row_;
  std::size_t frames_ = 0;
  long previous_frame_ = 0;
  double previous_t_s_ = 0.0;
};

/// Reads a pose CSV one row at a time, with every check that read_pose_csv (pose_csv.hpp)
/// documents; the header is read and checked by the constructor.
class PoseCsvFrameReader {
 public:
  explicit PoseCsvFrameReader(const std::string& path);
  /// Reads the next pose; false at the end of the file.
  bool next(TimedPose& pose);
  /// 1-based number of the line last read.
  long line() const { return in_.line(); }
  double fraction_read() const { return in_.fraction_read(); }

 private:
  io::CsvReader in_;
  std::vector<std::string> fields_;
  bool any_ = false;
  double previous_t_s_ = 0.0;
};

}  // namespace foresight::track
