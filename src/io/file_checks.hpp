#pragma once
// Plausibility bounds shared by the importers (src/track, src/detect). Internal to the library.

namespace foresight::io {

/// Largest |coordinate| accepted from a file, in metres: anything beyond is a unit or export
/// error, not an arena.
inline constexpr double kMaxAbsCoordinateM = 1e3;

}  // namespace foresight::io
