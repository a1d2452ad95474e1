// The plain pose CSV (see foresight/pose_csv.hpp).
#include "foresight/pose_csv.hpp"

#include <charconv>
#include <cmath>
#include <string>
#include <system_error>
#include <vector>

#include "foresight/error.hpp"
#include "io/csv_reader.hpp"
#include "track/file_checks.hpp"
#include "track/frame_readers.hpp"

namespace foresight {
namespace {

constexpr const char* kHeader = "t_s,x_m,y_m,theta_rad";
constexpr std::size_t kFields = 4;

std::string joined(const std::vector<std::string>& fields) {
  std::string s;
  for (std::size_t i = 0; i < fields.size(); ++i) s += (i ? "," : "") + fields[i];
  return s;
}

bool is_blank(const std::vector<std::string>& fields) {
  return fields.size() == 1 && fields[0].find_first_not_of(" \t\r") == std::string::npos;
}

/// Appends the shortest text that reads back as `value`.
void append_number(std::string& out, double value) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, ec == std::errc() ? end : buffer);
}

void append_row(std::string& out, double t_s, const Pose2& p) {
  append_number(out, t_s);
  out += ',';
  append_number(out, p.x_m);
  out += ',';
  append_number(out, p.y_m);
  out += ',';
  append_number(out, p.theta_rad);
  out += '\n';
}

TimedPose read_row(const io::CsvReader& in, const std::vector<std::string>& fields) {
  if (fields.size() != kFields) {
    throw InputError::at_line(in.path(), in.line(),
                              "row has " + std::to_string(fields.size()) + " fields, expected 4");
  }
  TimedPose p;
  p.t_s = in.number(fields[0], "t_s");
  p.pose.x_m = in.number(fields[1], "x_m");
  p.pose.y_m = in.number(fields[2], "y_m");
  p.pose.theta_rad = in.number(fields[3], "theta_rad");
  if (std::abs(p.pose.x_m) > track::kMaxAbsCoordinate_m ||
      std::abs(p.pose.y_m) > track::kMaxAbsCoordinate_m) {
    throw InputError::at_line(in.path(), in.line(),
                              "coordinate beyond 1000 m is not a plausible floor position");
  }
  return p;
}

}  // namespace

namespace track {

PoseCsvFrameReader::PoseCsvFrameReader(const std::string& path)
    : in_((require_non_empty_file(path), path)) {
  if (!in_.next(fields_)) throw InputError::in_file(path, "file is empty");
  if (joined(fields_) != kHeader) {
    throw InputError::at_line(path, in_.line(),
                              "header is '" + joined(fields_) + "', expected '" + kHeader + "'");
  }
}

bool PoseCsvFrameReader::next(TimedPose& pose) {
  while (in_.next(fields_)) {
    if (is_blank(fields_)) continue;
    const TimedPose p = read_row(in_, fields_);
    if (any_ && !(p.t_s > previous_t_s_)) {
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

std::vector<TimedPose> read_pose_csv(const std::string& path) {
  track::PoseCsvFrameReader reader(path);
  std::vector<TimedPose> poses;
  TimedPose p;
  while (reader.next(p)) poses.push_back(p);
  return poses;
}

std::string format_pose_csv(const std::vector<TimedPose>& poses) {
  std::string out = std::string(kHeader) + "\n";
  for (const TimedPose& p : poses) append_row(out, p.t_s, p.pose);
  return out;
}

std::string format_pose_csv(const FloorTrack& track) {
  std::string out = std::string(kHeader) + "\n";
  for (std::size_t i = 0; i < track.size(); ++i)
    if (track.valid[i]) append_row(out, track.t_s[i], track.pose[i]);
  return out;
}

}  // namespace foresight
