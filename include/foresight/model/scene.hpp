#pragma once
/// \file The scene: everything a rollout needs and nothing it changes. Built once, shared by all
/// rollouts and threads (the immutable model; each rollout owns its mutable state).
#include <memory>
#include <string>

#include "foresight/control/controller.hpp"
#include "foresight/control/fault.hpp"
#include "foresight/export.hpp"
#include "foresight/model/arena.hpp"
#include "foresight/model/calibration.hpp"
#include "foresight/model/fidelity.hpp"
#include "foresight/model/robot_model.hpp"

namespace foresight {

/// The immutable description of what is simulated.
struct Scene {
  RobotModel robot;
  Arena arena;
  Calibration calibration;
  Fidelity fidelity;
  Faults faults;  ///< the simulated robot's faults, with their onsets (none by default)
  std::shared_ptr<const Controller> controller = std::make_shared<ObstacleAvoidanceController>();
};

/// Where a scene comes from. Empty paths mean the shipped files.
struct SceneFiles {
  std::string robot_urdf;
  std::string arena_urdf;
  std::string calibration_yaml;
  std::string fidelity = "minimal";        ///< a preset name or a .yaml file
  std::string controller = "braitenberg";  ///< a name of controllers.hpp
};

/// Loads robot, arena, calibration and fidelity, and makes the controller. Throws InputError for
/// any bad file, FieldError (controller) for an unknown controller.
FORESIGHT_API Scene load_scene(const SceneFiles& files);

}  // namespace foresight
