// The controllers by name (see control/controllers.hpp).
#include "control/controllers.hpp"

#include "control/wall_follower.hpp"
#include "foresight/core/error.hpp"

namespace foresight {

std::vector<std::string> controller_names() { return {"braitenberg", "wall_follower"}; }

std::shared_ptr<const Controller> make_controller(const std::string& name) {
  if (name == "braitenberg") return std::make_shared<ObstacleAvoidanceController>();
  if (name == "wall_follower") return std::make_shared<WallFollowerController>();
  std::string known;
  for (const std::string& n : controller_names()) known += (known.empty() ? "" : ", ") + n;
  throw FieldError("controller", "unknown controller '" + name + "' (known: " + known + ")");
}

}  // namespace foresight
