#pragma once
// Whole-file checks shared by the importers (src/track, src/detect). Internal to the library.
#include <string>

namespace foresight::io {

/// Largest |coordinate| accepted from a file, in metres: anything beyond is a unit or export
/// error, not an arena.
inline constexpr double kMaxAbsCoordinateM = 1e3;

/// Throws InputError `file: what` when `path` is a directory or holds no bytes. A file that
/// cannot be opened is left to the reader (which names it).
void require_non_empty_file(const std::string& path);

/// Throws InputError `file:line: ...` when the file's last byte is not a line break: a machine
/// export always ends its last row with one, so its absence means the file was cut short.
/// `last_line` is the 1-based number of the last line, for the message.
void require_final_line_break(const std::string& path, long last_line);

}  // namespace foresight::io
