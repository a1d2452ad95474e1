#include "study/swarm_figure_data.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "study/result_json.hpp"

namespace foresight {

void add_swarm_figure_data(nlohmann::json& data, const SwarmDetectionRun& run,
                           std::vector<nlohmann::json> observed_paths,
                           const nlohmann::json& figure) {
  nlohmann::json& bodies = data.at("bodies");
  if (bodies.size() != run.robots.size() || observed_paths.size() != run.robots.size())
    throw std::invalid_argument("add_swarm_figure_data: " + std::to_string(bodies.size()) +
                                " bodies, " + std::to_string(run.robots.size()) + " runs and " +
                                std::to_string(observed_paths.size()) + " paths");
  data["figure"] = figure;
  for (std::size_t k = 0; k < run.robots.size(); ++k) {
    nlohmann::json& body = bodies[k];
    const std::vector<DetectionWindow>& windows = run.robots[k].windows;
    bool flagged = false;
    for (std::size_t i = 0; i < windows.size(); ++i) {
      const DetectionWindow& w = windows[i];
      if (w.skipped || !w.fault) continue;
      flagged = true;
      if (!w.endpoints.empty()) body["windows"][i] = window_json(w, true);
    }
    body["flagged"] = flagged;
    body["observed_path"] = std::move(observed_paths[k]);
  }
}

}  // namespace foresight
