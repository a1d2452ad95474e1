#pragma once
/// \file The scene: everything a rollout needs and nothing it changes. Built once, shared by all
/// rollouts and threads (the immutable model; each rollout owns its mutable state).
#include <memory>
#include <string>

#include "foresight/arena.hpp"
#include "foresight/calibration.hpp"
#include "foresight/controller.hpp"
#include "foresight/fidelity.hpp"
#include "foresight/robot_model.hpp"

namespace foresight {

/// The immutable description of what is simulated.
struct Scene {
  RobotModel robot;
  Arena arena;
  Calibration calibration;
  Fidelity fidelity;
  WheelFault fault;  ///< the simulated robot's fault (healthy by default)
  std::shared_ptr<const Controller> controller = std::make_shared<ObstacleAvoidanceController>();
};

/// Where a scene comes from. Empty paths mean the shipped files.
struct SceneFiles {
  std::string robot_urdf;
  std::string arena_urdf;
  std::string calibration_yaml;
  std::string fidelity = "minimal";  ///< a preset name or a .yaml file
};

/// Path of a file shipped with foresight (models/, calibration/, data/), e.g.
/// shipped_path("models/epuck/epuck.urdf"). The environment variable FORESIGHT_HOME, when set,
/// replaces the source directory the build was made from.
std::string shipped_path(const std::string& relative);

/// Loads robot, arena, calibration and fidelity. Throws InputError for any bad file.
Scene load_scene(const SceneFiles& files);

}  // namespace foresight
