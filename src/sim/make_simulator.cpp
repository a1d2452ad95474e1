#include "foresight/sim/make_simulator.hpp"

#include "foresight/core/error.hpp"
#include "sim/bullet/rigid_body_simulator.hpp"
#include "sim/kinematic_simulator.hpp"

namespace foresight {

std::unique_ptr<Simulator> make_simulator(const Scene& scene) {
  validate(scene.fidelity, "fidelity " + scene.fidelity.name);
  if (scene.fidelity.dynamics == Dynamics::rigid_body)
    return std::make_unique<RigidBodySimulator>(scene);
  return std::make_unique<KinematicSimulator>(scene);
}

}  // namespace foresight
