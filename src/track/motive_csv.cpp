// Reading a whole OptiTrack Motive CSV export (see foresight/track/motive_csv.hpp).
#include "foresight/track/motive_csv.hpp"

#include <cstddef>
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

}  // namespace foresight
