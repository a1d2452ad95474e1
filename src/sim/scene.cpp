#include "foresight/scene.hpp"

#include <cstdlib>

namespace foresight {

std::string shipped_path(const std::string& relative) {
  const char* home = std::getenv("FORESIGHT_HOME");
  const std::string root = (home != nullptr && *home != '\0') ? home : FORESIGHT_SOURCE_DIR;
  return root + "/" + relative;
}

Scene load_scene(const SceneFiles& files) {
  const auto or_shipped = [](const std::string& path, const char* fallback) {
    return path.empty() ? shipped_path(fallback) : path;
  };
  Scene scene;
  scene.robot = load_robot(or_shipped(files.robot_urdf, "models/epuck/epuck.urdf"));
  scene.arena = load_arena(or_shipped(files.arena_urdf, "models/arena/arena.urdf"));
  scene.calibration =
      load_calibration(or_shipped(files.calibration_yaml, "calibration/epuck.yaml"));
  scene.fidelity = load_fidelity(files.fidelity);
  return scene;
}

}  // namespace foresight
