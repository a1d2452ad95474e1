#include "foresight/model/scene.hpp"

#include "control/controllers.hpp"
#include "io/shipped_files.hpp"

namespace foresight {

Scene load_scene(const SceneFiles& files) {
  Scene scene;
  scene.controller = make_controller(files.controller);
  scene.robot = load_robot(or_shipped(files.robot_urdf, default_robot_urdf));
  scene.arena = load_arena(or_shipped(files.arena_urdf, default_arena_urdf));
  scene.calibration =
      load_calibration(or_shipped(files.calibration_yaml, default_calibration_yaml));
  scene.fidelity = load_fidelity(files.fidelity);
  return scene;
}

}  // namespace foresight
