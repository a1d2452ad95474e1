// Reading the plain pose CSV row by row (see foresight/track/pose_csv.hpp).
#include "track/pose_csv_frame_reader.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "foresight/core/error.hpp"
#include "io/csv_reader.hpp"
#include "io/file_checks.hpp"

namespace foresight {
namespace {

constexpr std::size_t kPoseFields = 4;

TimedPose read_row(const io::CsvReader& in, const std::vector<std::string>& fields) {
  if (fields.size() != kPoseFields) {
    throw InputError::at_line(in.path(), in.line(),
                              "row has " + std::to_string(fields.size()) + " fields, expected 4");
  }
  TimedPose p;
  p.t_s = in.number(fields[0], "t_s");
  p.pose.x_m = in.number(fields[1], "x_m");
  p.pose.y_m = in.number(fields[2], "y_m");
  p.pose.theta_rad = in.number(fields[3], "theta_rad");
  io::require_floor_position(in, p.pose.x_m, p.pose.y_m);
  return p;
}

}  // namespace

namespace track {

PoseCsvFrameReader::PoseCsvFrameReader(io::CsvReader&& in, bool live)
    : in_(std::move(in)), live_(live) {
  const std::string& path = in_.path();
  if (!in_.next(fields_)) throw InputError::in_file(path, "file is empty");
  if (io::joined(fields_) != kPoseCsvHeader) {
    throw InputError::at_line(
        path, in_.line(),
        "header is '" + io::joined(fields_) + "', expected '" + kPoseCsvHeader + "'");
  }
}

bool PoseCsvFrameReader::next(TimedPose& pose) {
  while (in_.next(fields_)) {
    if (io::is_blank_line(fields_)) continue;
    const TimedPose p = read_row(in_, fields_);
    if (!live_ && any_ && !(p.t_s > previous_t_s_)) {
      throw InputError::at_line(in_.path(), in_.line(),
                                "t_s " + fields_[0] + " does not increase (previous row at " +
                                    std::to_string(previous_t_s_) + " s)");
    }
    any_ = true;
    previous_t_s_ = p.t_s;
    pose = p;
    return true;
  }
  return false;
}

}  // namespace track

}  // namespace foresight
