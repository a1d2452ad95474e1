#pragma once
// open_body_stream (track/body_stream.hpp) on an input already open (whose first
// bytes may have been peeked at, as open_track_stream does). Internal to the library.
#include <memory>

#include "io/csv_reader.hpp"
#include "track/body_stream.hpp"

namespace foresight::track {

/// Reads `in` as open_body_stream reads a path (options.follow is `in`'s already).
std::unique_ptr<BodyStream> open_body_stream(io::CsvReader&& in, const BodyStreamOptions& options);

}  // namespace foresight::track
