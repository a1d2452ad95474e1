#pragma once
/// \file The controllers by name, as the command's --controller and a scene take them.
#include <memory>
#include <string>
#include <vector>

#include "foresight/control/controller.hpp"

namespace foresight {

/// "braitenberg" (the spec's obstacle avoidance, the default) and "wall_follower".
std::vector<std::string> controller_names();

/// The controller named `name`. Throws FieldError (controller) naming the known ones otherwise.
std::shared_ptr<const Controller> make_controller(const std::string& name);

}  // namespace foresight
