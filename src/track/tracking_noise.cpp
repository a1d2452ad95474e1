// The tracking's own noise (see foresight/track/tracking_noise.hpp).
#include "foresight/track/tracking_noise.hpp"

#include <cmath>

namespace foresight {

void TrackingNoiseEstimator::add(double t_s, const Pose2& pose) {
  const double heading =
      frames_ == 0 ? pose.theta_rad : unwrapped_[1] + wrap_angle(pose.theta_rad - p_[1].theta_rad);
  if (frames_ >= 2) {
    const double a = t_[1] - t_[0], b = t_s - t_[1];
    if (a > 0.0 && std::abs(b - a) <= 0.01 * a) {
      const double dx = pose.x_m - 2.0 * p_[1].x_m + p_[0].x_m;
      const double dy = pose.y_m - 2.0 * p_[1].y_m + p_[0].y_m;
      const double dh = heading - 2.0 * unwrapped_[1] + unwrapped_[0];
      sum_position_ += 0.5 * (dx * dx + dy * dy);
      sum_heading_ += dh * dh;
      ++count_;
    }
  }
  t_[0] = t_[1], p_[0] = p_[1], unwrapped_[0] = unwrapped_[1];
  t_[1] = t_s, p_[1] = pose, unwrapped_[1] = heading;
  if (frames_ < 2) ++frames_;
}

TrackingNoise TrackingNoiseEstimator::estimate() const {
  if (count_ == 0) return {};
  return {std::sqrt(sum_position_ / double(count_) / 6.0),
          std::sqrt(sum_heading_ / double(count_) / 6.0), count_};
}

TrackingNoise estimate_tracking_noise(const RobotTrack& track) {
  TrackingNoiseEstimator e;
  for (std::size_t i = 0; i < track.size(); ++i) e.add(track.t_s[i], track.pose[i]);
  return e.estimate();
}

}  // namespace foresight
