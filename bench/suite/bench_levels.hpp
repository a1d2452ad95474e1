#pragma once
/// \file The levels of the speed-versus-accuracy suite: every fidelity preset, and each axis
/// moved between them.
#include <string>
#include <vector>

#include "foresight/model/fidelity.hpp"

namespace foresight {

/// One point of the suite: a preset, or a preset with one axis moved.
struct BenchLevel {
  std::string name;   ///< "minimal", or e.g. "raycast rays_per_sensor=3"
  std::string axis;   ///< "preset", or the axis moved: rays_per_sensor, dt_s, substeps,
                      ///< sensor_refresh_hz, dynamics
  Fidelity fidelity;  ///< fidelity.name is `name`
};

/// The suite's levels: the presets minimal, raycast, dynamic; rays per sensor 1, 3, 5 (raycast,
/// whose preset has 7) and 1 (dynamic); time step 5, 2, 1 ms (minimal); sensor refresh 64 Hz
/// (minimal) and every control step (raycast); physics sub-steps 1, 2, 8 (dynamic); dynamics on
/// with the minimal model's lookup sensors (rigid_body + lookup), and off under the dynamic
/// preset's sensors (that is raycast itself).
std::vector<BenchLevel> bench_levels();

/// The levels of `names` (comma-separated level names, or "all"); throws InputError naming an
/// unknown one and listing the known.
std::vector<BenchLevel> select_bench_levels(const std::string& names);

}  // namespace foresight
