#pragma once
// The checks of a swarm's start that every simulator of swarms shares (Simulator::
// check_swarm_start): internal to the library.
#include "foresight/rollout/simulator.hpp"

namespace foresight {

/// Throws InputError as Simulator::check_swarm_start describes, for robots whose bodies are
/// circles of radius `body_radius_m` about their poses (two overlap when their centres are
/// closer than 2 body_radius_m, less 1 nm); each simulated robot's start, and each replayed
/// robot's first pose, goes through simulator.check_start.
void require_swarm_layout(const Simulator& simulator, const SwarmStart& start,
                          double body_radius_m);

}  // namespace foresight
