#pragma once
/// \file The tracking's own noise, estimated from a tracked run: a motion-capture system reports
/// each frame's pose with white jitter on top of the robot's smooth motion, so the second
/// difference of three consecutive, equally spaced frames,
///     x_{k+1} - 2 x_k + x_{k-1},
/// is that jitter (variance 6 sigma^2) plus the motion's acceleration over two frame intervals
/// (negligible at motion-capture rates). sigma = sqrt(mean of squared second differences / 6),
/// per position coordinate (pooled) and for the heading (unwrapped).
#include <cstddef>

#include "foresight/core/pose.hpp"
#include "foresight/export.hpp"
#include "foresight/track/tracked_pose.hpp"

namespace foresight {

/// What the tracking adds to each frame, as standard deviations.
struct TrackingNoise {
  double position_sd_m = 0.0;  ///< per coordinate
  double heading_sd_rad = 0.0;
  long second_differences = 0;  ///< how many triples of frames the estimate rests on
};

/// A running estimate over frames given one by one, in time order (a stream of any length).
class FORESIGHT_API TrackingNoiseEstimator {
 public:
  /// Takes the next frame. Triples whose two intervals differ by more than 1 % (a dropped frame
  /// between them) are left out.
  void add(double t_s, const Pose2& pose);
  /// The estimate so far (zeros before the first usable triple).
  TrackingNoise estimate() const;

 private:
  int frames_ = 0;  // frames seen, up to 2
  double t_[2]{};
  Pose2 p_[2];
  double unwrapped_[2]{};
  double sum_position_ = 0.0, sum_heading_ = 0.0;
  long count_ = 0;
};

/// The estimate over a whole track.
FORESIGHT_API TrackingNoise estimate_tracking_noise(const RobotTrack& track);

}  // namespace foresight
