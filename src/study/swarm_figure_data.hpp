#pragma once
// What `detect --swarm --figures` draws from (figure kind detect_swarm, scripts/plot_figures.py):
// every robot's track, its windows and their p-values, and the predicted endpoints of the windows
// that raised a robot's flag.
#include <nlohmann/json.hpp>
#include <vector>

#include "foresight/detect/detector.hpp"

namespace foresight {

/// Adds to `data`, a swarm run's record (add_swarm_run_json's: `bodies` in the order of
/// run.bodies, their windows without endpoints), what the swarm figures draw besides it:
/// `figure` (figure_context's object) and per body `observed_path` (observed_paths[k], the
/// robot's track sampled as ObservedPath samples it: [[t_s, x_m, y_m]...]), `flagged` (whether
/// any of its windows raised the flag) and, in each of its windows that raised the flag, the
/// predicted endpoints (`endpoints_m` [[x, y]...], when the run kept them), drawn as clouds.
/// Throws std::invalid_argument when `data["bodies"]`, run.robots and observed_paths differ in
/// count (a caller's error).
void add_swarm_figure_data(nlohmann::json& data, const SwarmDetectionRun& run,
                           std::vector<nlohmann::json> observed_paths,
                           const nlohmann::json& figure);

}  // namespace foresight
