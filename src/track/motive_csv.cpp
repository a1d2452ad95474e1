// Reading a whole OptiTrack Motive CSV export (see foresight/track/motive_csv.hpp).
#include "foresight/track/motive_csv.hpp"

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

#include "foresight/core/error.hpp"
#include "track/motive_frame_reader.hpp"

namespace foresight {

std::size_t TrackedBody::valid_count() const {
  std::size_t n = 0;
  for (const TrackedSample& s : samples) n += s.valid ? 1 : 0;
  return n;
}

MotiveTake read_motive_csv(const std::string& path) {
  track::MotiveFrameReader reader(path);
  MotiveTake take = reader.take();
  std::vector<TrackedSample> frame;
  while (reader.next(frame))
    for (std::size_t b = 0; b < frame.size(); ++b) take.bodies[b].samples.push_back(frame[b]);
  return take;
}

const TrackedBody& find_body(const MotiveTake& take, const std::string& name) {
  std::string names;
  for (const TrackedBody& b : take.bodies) {
    if (b.name == name) return b;
    names += (names.empty() ? "" : ", ") + b.name;
  }
  throw InputError::at_line(take.source_file, take.name_row_line,
                            "no rigid body named '" + name + "' (bodies: " + names + ")");
}

namespace {
/// `cells` copies of `text`, each after a comma.
std::string repeated_cells(const std::string& text, int cells) {
  std::string s;
  for (int i = 0; i < cells; ++i) s += "," + text;
  return s;
}
}  // namespace

std::string format_motive_csv(const MotiveTake& take, const std::string& capture_start_time) {
  if (take.bodies.empty()) throw InputError("Motive export: no rigid body");
  const std::vector<TrackedSample>& frames = take.bodies.front().samples;
  if (frames.empty()) throw InputError("Motive export: no frames");
  if (take.take_name.find_first_of(",\"\r\n") != std::string::npos)
    throw InputError("Motive export: take name '" + take.take_name +
                     "' cannot be written (a comma, quote or line break)");
  for (const TrackedBody& b : take.bodies) {
    if (b.name.empty() || b.name.find_first_of(",\"\r\n") != std::string::npos ||
        b.id.find_first_of(",\"\r\n") != std::string::npos)
      throw InputError("Motive export: body name '" + b.name + "' or ID '" + b.id +
                       "' cannot be written (empty, or with a comma, quote or line break)");
    if (b.samples.size() != frames.size())
      throw InputError("Motive export: body '" + b.name + "' has " +
                       std::to_string(b.samples.size()) + " frames, the first body " +
                       std::to_string(frames.size()));
    for (std::size_t f = 0; f < frames.size(); ++f)
      if (b.samples[f].frame != frames[f].frame || b.samples[f].t_s != frames[f].t_s)
        throw InputError("Motive export: body '" + b.name + "' frame " + std::to_string(f) +
                         " is not the first body's");
  }
  for (std::size_t f = 1; f < frames.size(); ++f)
    if (!(frames[f].frame > frames[f - 1].frame) ||
        !(std::round(frames[f].t_s * 1e6) > std::round(frames[f - 1].t_s * 1e6)))
      throw InputError("Motive export: frame numbers and times (to the microsecond) must increase");
  const bool ids = !take.bodies.front().id.empty();
  char number[64];
  const auto fixed = [&number](double v) {
    std::snprintf(number, sizeof number, "%.6f", v);
    return std::string(number);
  };
  const std::string rate = fixed(take.export_frame_rate_hz);
  const std::string count = std::to_string(frames.size());
  std::string text = "Format Version,1.23,Take Name," + take.take_name +
                     ",Take Notes,,Capture Frame Rate," + rate + ",Export Frame Rate," + rate +
                     ",Capture Start Time," + capture_start_time + ",Total Frames in Take," +
                     count + ",Total Exported Frames," + count +
                     ",Rotation Type,Quaternion,Length Units,Meters,Coordinate Space,Global\n\n";
  std::string type = ",Type", name = ",Name", id = ",ID", group = ",",
              axis = "Frame,Time (Seconds)";
  for (const TrackedBody& b : take.bodies) {
    type += repeated_cells("Rigid Body", 8);
    name += repeated_cells(b.name, 8);
    id += repeated_cells("\"" + b.id + "\"", 8);
    group += ",Rotation,Rotation,Rotation,Rotation,Position,Position,Position,Mean Marker Error";
    axis += ",X,Y,Z,W,X,Y,Z,";
  }
  text += type + "\n" + name + "\n" + (ids ? id + "\n" : "") + group + "\n" + axis + "\n";
  for (std::size_t f = 0; f < frames.size(); ++f) {
    text += std::to_string(frames[f].frame) + "," + fixed(frames[f].t_s);
    for (const TrackedBody& b : take.bodies) {
      const TrackedSample& s = b.samples[f];
      if (!s.valid) {
        text += repeated_cells("", 8);
        continue;
      }
      for (const double v : {s.qx, s.qy, s.qz, s.qw, s.x_m, s.y_m, s.z_m, s.mean_marker_error_m}) {
        if (!std::isfinite(v) || std::abs(v) > 1000.0)
          throw InputError("Motive export: body '" + b.name + "' frame " + std::to_string(s.frame) +
                           " has a value that is not finite or beyond 1000");
        text += "," + fixed(v);
      }
    }
    text += "\n";
  }
  return text;
}

}  // namespace foresight
