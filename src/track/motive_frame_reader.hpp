#pragma once
// Reading a Motive CSV export one frame at a time, so that a long run need not be held in
// memory; read_motive_csv is a loop over it. Internal to the library.
#include <cstddef>
#include <string>
#include <vector>

#include "foresight/track/motive_csv.hpp"
#include "io/csv_reader.hpp"

namespace foresight::track {

struct BodyColumns;

/// Reads an OptiTrack Motive CSV export one data row at a time, with every check that
/// read_motive_csv (foresight/track/motive_csv.hpp) documents; the header is read and checked by
/// the constructor.
class MotiveFrameReader {
 public:
  explicit MotiveFrameReader(const std::string& path);
  /// Reads from an open reader (whose first bytes may have been peeked at). `live`: a stream
  /// read as it is written (body_stream.hpp), where rows out of order are left to the caller to
  /// drop and the end has no checks (a live stream may stop anywhere).
  explicit MotiveFrameReader(io::CsvReader&& in, bool live = false);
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
  /// The reader it reads from (its line number, its unfinished last line).
  const io::CsvReader& input() const { return in_; }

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
  bool live_ = false;
};

}  // namespace foresight::track
