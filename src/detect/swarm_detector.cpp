// The swarm detector (see foresight/detect/detector.hpp detect_swarm, detect/swarm_detector.hpp).
#include "detect/swarm_detector.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "core/rng.hpp"
#include "foresight/core/error.hpp"
#include "foresight/core/robot_io.hpp"

namespace foresight {

std::string to_string(NeighbourModel model) {
  return model == NeighbourModel::simulated ? "simulated" : "replayed";
}

NeighbourModel parse_neighbour_model(const std::string& text) {
  for (const NeighbourModel m : {NeighbourModel::replayed, NeighbourModel::simulated})
    if (text == to_string(m)) return m;
  throw FieldError("neighbours", "must be replayed or simulated, got '" + text + "'");
}

std::uint64_t swarm_window_seed(std::uint64_t seed, int index, int robot) {
  Rng rng(seed, static_cast<std::uint64_t>(index) +
                    static_cast<std::uint64_t>(robot) * kRobotStreamStride);
  return rng.next();
}

ReplayedRobot replayed_path(const RobotTrack& track, double t0_s, std::int64_t control_steps,
                            double max_gap_s) {
  ReplayedRobot r;
  PoseAtTime at = pose_at(track, t0_s, max_gap_s);
  if (!at.available) {
    // Its last known pose: the last frame before t0 (pose_at counts one within 1 us as at t0).
    const auto after = std::lower_bound(track.t_s.begin(), track.t_s.end(), t0_s);
    if (after == track.t_s.begin()) return r;
    at.pose = track.pose[std::size_t(after - track.t_s.begin()) - 1];
  }
  r.poses.reserve(std::size_t(control_steps) + 1);
  r.poses.push_back(at.pose);
  for (std::int64_t k = 1; k <= control_steps; ++k) {
    const PoseAtTime p = pose_at(track, t0_s + double(k) * kControlPeriodS, max_gap_s);
    r.poses.push_back(p.available ? p.pose : r.poses.back());
  }
  return r;
}

}  // namespace foresight
