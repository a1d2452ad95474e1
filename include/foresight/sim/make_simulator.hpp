#pragma once
/// \file The simulator a fidelity asks for: kinematic (with lookup or ray-cast sensors) or
/// rigid-body.
#include <memory>

#include "foresight/export.hpp"
#include "foresight/model/scene.hpp"
#include "foresight/rollout/simulator.hpp"

namespace foresight {

/// The simulator for the scene's fidelity; it keeps the scene alive as long as it needs it.
/// Throws InputError when the fidelity asks for something this build cannot simulate.
FORESIGHT_API std::unique_ptr<Simulator> make_simulator(std::shared_ptr<const Scene> scene);

/// The same for a copy of `scene` (the caller's scene may then go).
FORESIGHT_API std::unique_ptr<Simulator> make_simulator(const Scene& scene);

}  // namespace foresight
