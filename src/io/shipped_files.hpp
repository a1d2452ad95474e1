#pragma once
/// \file Where the files shipped with foresight are: the models, the calibration, the plotting
/// scripts and the sample data.
#include <string>

namespace foresight {

/// Path of a file shipped with foresight (models/, calibration/, scripts/, data/), e.g.
/// shipped_path("models/epuck/epuck.urdf"): under DATADIR/foresight in the nearest folder above
/// the library or program holding foresight's code (in the build tree, build/share/foresight
/// links the source folders; installed, PREFIX/share/foresight, wherever the tree was moved).
/// The environment variable FORESIGHT_HOME, when set, replaces it.
std::string shipped_path(const std::string& relative);

/// The shipped e-puck URDF, the shipped 800 mm arena URDF and the shipped calibration.
std::string default_robot_urdf();
std::string default_arena_urdf();
std::string default_calibration_yaml();

/// `path`, or the shipped file `fallback()` when `path` is empty.
std::string or_shipped(const std::string& path, std::string (*fallback)());

}  // namespace foresight
