#pragma once
// Reading a pose CSV one row at a time, so that a long run need not be held in memory;
// read_pose_csv is a loop over it. Internal to the library.
#include <string>
#include <vector>

#include "foresight/track/pose_csv.hpp"
#include "io/csv_reader.hpp"

namespace foresight::track {

/// Reads a pose CSV one row at a time, with every check that read_pose_csv (pose_csv.hpp)
/// documents; the header is read and checked by the constructor.
class PoseCsvFrameReader {
 public:
  explicit PoseCsvFrameReader(const std::string& path) : PoseCsvFrameReader(io::CsvReader(path)) {}
  /// Reads from an open reader (whose first bytes may have been peeked at).
  /// `live`: as MotiveFrameReader's (rows out of order are given, left to the caller).
  explicit PoseCsvFrameReader(io::CsvReader&& in, bool live = false);
  /// Reads the next pose; false at the end of the file.
  bool next(TimedPose& pose);
  /// 1-based number of the line last read.
  long line() const { return in_.line(); }
  /// The end-of-file check of the last row's line break (CsvReader::require_final_line_break).
  void require_final_line_break() const { in_.require_final_line_break(); }
  double fraction_read() const { return in_.fraction_read(); }
  /// The reader it reads from (its unfinished last line).
  const io::CsvReader& input() const { return in_; }

 private:
  io::CsvReader in_;
  std::vector<std::string> fields_;
  bool any_ = false;
  double previous_t_s_ = 0.0;
  bool live_ = false;
};

}  // namespace foresight::track
