#pragma once
/// \file The simulator a fidelity asks for: kinematic (with lookup or ray-cast sensors) or
/// rigid-body.
#include <memory>

#include "foresight/model/scene.hpp"
#include "foresight/rollout/simulator.hpp"

namespace foresight {

/// The simulator for the scene's fidelity. The scene must outlive it. Throws InputError when the
/// fidelity asks for something this build cannot simulate.
std::unique_ptr<Simulator> make_simulator(const Scene& scene);

}  // namespace foresight
