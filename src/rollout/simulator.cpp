#include "foresight/rollout/simulator.hpp"

namespace foresight {

void Simulator::rollouts(const StartPose& start, std::int64_t control_steps, std::uint64_t seed,
                         std::uint64_t first_stream, int count, Pose2* out) const {
  for (int i = 0; i < count; ++i)
    out[i] = rollout(start, control_steps, seed, first_stream + std::uint64_t(i), nullptr);
}

}  // namespace foresight
