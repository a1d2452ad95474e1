#include "foresight/sim/make_simulator.hpp"

#include <utility>

#include "foresight/core/error.hpp"
#include "sim/bullet/rigid_body_simulator.hpp"
#include "sim/kinematic_simulator.hpp"

namespace foresight {

std::unique_ptr<Simulator> make_simulator(std::shared_ptr<const Scene> scene) {
  if (!scene) throw InputError("make_simulator: no scene");
  validate(scene->fidelity, "fidelity " + scene->fidelity.name);
  if (scene->fidelity.dynamics == Dynamics::rigid_body)
    return std::make_unique<RigidBodySimulator>(std::move(scene));
  return std::make_unique<KinematicSimulator>(std::move(scene));
}

std::unique_ptr<Simulator> make_simulator(const Scene& scene) {
  return make_simulator(std::make_shared<const Scene>(scene));
}

}  // namespace foresight
