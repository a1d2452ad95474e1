#pragma once
/// \file Writing output files so that a failure never leaves half a file behind.
#include <string>

namespace foresight {

/// Writes `content` to `path` atomically: to a temporary file in the same directory, then
/// renamed over `path`. On any failure the temporary is removed and InputError is thrown
/// naming `path`; `path` itself is untouched.
void write_file_atomically(const std::string& path, const std::string& content);

/// Throws InputError unless a file could be created at `path` (its directory exists and is
/// writable). Called before long work starts, so that an unwritable output is refused early.
void require_writable(const std::string& path);

}  // namespace foresight
