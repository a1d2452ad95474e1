#pragma once
/// \file Which of the tracking formats a file or stream holds, told by its first bytes (read
/// with a peek, so that a pipe is not consumed): a Motive CSV export, the plain pose CSV
/// (pose_csv.hpp) or frame lines (body_stream.hpp).
#include <cstddef>
#include <string_view>

namespace foresight {

enum class TrackFormat { motive, poses, frames, unknown };

/// Bytes of the first line that tell the format apart.
inline constexpr std::size_t kTrackFormatBytes = 16;

/// The format of an input whose first bytes are `head` (kTrackFormatBytes, or all there are).
inline TrackFormat track_format(std::string_view head) {
  const auto starts = [&](std::string_view prefix) {
    return head.substr(0, prefix.size()) == prefix;
  };
  if (starts("t_s,body,")) return TrackFormat::frames;
  if (starts("t_s,")) return TrackFormat::poses;
  if (starts("Format Version") || starts("\"Format Version")) return TrackFormat::motive;
  return TrackFormat::unknown;
}

}  // namespace foresight
