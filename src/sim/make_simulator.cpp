#include "foresight/error.hpp"
#include "foresight/simulator.hpp"
#include "sim/kinematic_simulator.hpp"

namespace foresight {

std::unique_ptr<Simulator> make_simulator(const Scene& scene) {
  const Fidelity& f = scene.fidelity;
  if (f.dynamics == Dynamics::kinematic && f.sensor == SensorModel::lookup)
    return std::make_unique<KinematicSimulator>(scene);
  throw InputError("fidelity " + f.name + " (" + to_string(f.dynamics) + " dynamics, " +
                   to_string(f.sensor) +
                   " sensors) is not available in this build: only the kinematic lookup model "
                   "(preset minimal) is implemented so far");
}

}  // namespace foresight
