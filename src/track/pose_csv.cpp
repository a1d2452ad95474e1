// The plain pose CSV (see foresight/track/pose_csv.hpp).
#include "foresight/track/pose_csv.hpp"

#include <charconv>
#include <string>
#include <system_error>
#include <vector>

#include "foresight/track/floor_track.hpp"
#include "track/pose_csv_frame_reader.hpp"

namespace foresight {
namespace {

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

}  // namespace

std::vector<TimedPose> read_pose_csv(const std::string& path) {
  track::PoseCsvFrameReader reader(path);
  std::vector<TimedPose> poses;
  TimedPose p;
  while (reader.next(p)) poses.push_back(p);
  return poses;
}

std::string format_pose_csv(const std::vector<TimedPose>& poses) {
  std::string out = std::string(kPoseCsvHeader) + "\n";
  for (const TimedPose& p : poses) append_row(out, p.t_s, p.pose);
  return out;
}

std::string format_pose_csv(const FloorTrack& track) {
  std::string out = std::string(kPoseCsvHeader) + "\n";
  for (std::size_t i = 0; i < track.size(); ++i)
    if (track.valid[i]) append_row(out, track.t_s[i], track.pose[i]);
  return out;
}

}  // namespace foresight
