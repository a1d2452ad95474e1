#include "foresight/io/shipped_files.hpp"

#include <cstdlib>

namespace foresight {

std::string shipped_path(const std::string& relative) {
  const char* home = std::getenv("FORESIGHT_HOME");
  const std::string root = (home != nullptr && *home != '\0') ? home : FORESIGHT_SOURCE_DIR;
  return root + "/" + relative;
}

std::string default_robot_urdf() { return shipped_path("models/epuck/epuck.urdf"); }
std::string default_arena_urdf() { return shipped_path("models/arena/arena.urdf"); }
std::string default_calibration_yaml() { return shipped_path("calibration/epuck.yaml"); }

std::string or_shipped(const std::string& path, std::string (*fallback)()) {
  return path.empty() ? fallback() : path;
}

}  // namespace foresight
