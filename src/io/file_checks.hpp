#pragma once
// Plausibility bounds shared by the importers (src/track, src/detect). Internal to the library.
#include <cmath>

#include "foresight/core/error.hpp"
#include "io/csv_reader.hpp"

namespace foresight::io {

/// Largest |coordinate| accepted from a file, in metres: anything beyond is a unit or export
/// error, not an arena.
inline constexpr double kMaxAbsCoordinateM = 1e3;

/// Throws InputError `file:line: ...` for the row `in` read last unless the floor position
/// (x_m, y_m) is within kMaxAbsCoordinateM.
inline void require_floor_position(const CsvReader& in, double x_m, double y_m) {
  if (std::abs(x_m) > kMaxAbsCoordinateM || std::abs(y_m) > kMaxAbsCoordinateM) {
    throw InputError::at_line(in.path(), in.line(),
                              "coordinate beyond 1000 m is not a plausible floor position");
  }
}

}  // namespace foresight::io
