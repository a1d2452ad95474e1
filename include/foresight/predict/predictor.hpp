#pragma once
/// \file Prediction: N noisy rollouts from one pose over a horizon, and their distribution.
#include <array>
#include <atomic>
#include <cstdint>
#include <vector>

#include "foresight/core/pose.hpp"
#include "foresight/export.hpp"
#include "foresight/rollout/simulator.hpp"

namespace foresight {

/// What to predict: one robot from `start`, or a swarm (rollout/simulator.hpp SwarmStart): robot 0
/// from `start`, robots 1, 2, ... from `others`, all with the same uncertainty, motion and t0,
/// among the robots `replayed` moves along their paths.
struct PredictionRequest {
  Pose2 start;
  double horizon_s = 5.0;  ///< rounded to whole 10 ms control steps
  int samples = 100;       ///< number of rollouts, 1..1000000
  std::uint64_t seed = 1;
  int threads = 0;  ///< 0: all hardware threads; results do not depend on it
  /// How uncertain the start is: each rollout draws its own (rollout/simulator.hpp StartPose).
  double start_position_sd_m = 0.0;
  double start_heading_sd_rad = 0.0;
  /// Whether the robot is already driving at the start (StartPose::moving): a start tracked
  /// during a run, as the detector's and the evaluations' are.
  bool start_moving = false;
  /// The run time at which the rollouts start (s, StartPose::t0_s): the scene's faults have
  /// onsets in run time.
  double t0_s = 0.0;
  /// When set, polled between chunks of rollouts: once it is true, predict() stops and throws
  /// Cancelled (core/cancel.hpp). The flag must outlive the call.
  const std::atomic<bool>* cancel = nullptr;
  std::vector<Pose2> others{};            ///< the other simulated robots of a swarm (robots 1, ...)
  std::vector<ReplayedRobot> replayed{};  ///< robots that follow given paths

  /// The start of robot 0 as the simulators take it.
  StartPose start_pose() const { return start_pose_of(start); }
  /// The start of a robot at `pose` with this request's uncertainty, motion and t0.
  StartPose start_pose_of(const Pose2& pose) const {
    StartPose s{pose, start_position_sd_m, start_heading_sd_rad};
    s.moving = start_moving;
    s.t0_s = t0_s;
    return s;
  }
  /// Whether this is a swarm (others or replayed robots).
  bool swarm() const { return !others.empty() || !replayed.empty(); }
  /// The swarm's start: robot 0, then the others; the replayed robots.
  SwarmStart swarm_start() const;
};

/// The predicted distribution of one robot's pose at start + horizon.
struct PoseDistribution {
  std::vector<Pose2> endpoints;                   ///< endpoint of rollout i at index i
  std::array<double, 2> mean_m{};                 ///< mean endpoint position (x, y)
  std::array<std::array<double, 2>, 2> cov_m2{};  ///< sample covariance (n - 1); 0 for one sample
  double mean_theta_rad = 0.0;                    ///< circular mean of the endpoint headings
};

/// The predicted distribution of the pose at start + horizon: robot 0's (its fields), and in a
/// swarm the other simulated robots' (`others`, robot j at index j - 1).
struct Prediction : PoseDistribution {
  double horizon_s = 0.0;  ///< the horizon actually simulated (whole control steps)
  std::int64_t control_steps = 0;
  int threads_used = 1;
  std::vector<PoseDistribution> others;
  /// Robot j's distribution (0: this one's fields).
  const PoseDistribution& robot(std::size_t j) const { return j == 0 ? *this : others[j - 1]; }
  /// Simulated robots: 1 + others.
  std::size_t robots() const { return 1 + others.size(); }
};

/// The largest uncertainty of a start: position sd (m) and heading sd (rad; degrees for a
/// command-line flag).
inline constexpr double kMaxStartPositionSdM = 0.1;
inline constexpr double kMaxStartHeadingSdDeg = 180.0;
inline constexpr double kMaxStartHeadingSdRad = 3.14159265358979323846;

/// Throws FieldError (start_position_sd_m, start_heading_sd_rad) unless the position sd is in
/// [0, kMaxStartPositionSdM] m and the heading sd in [0, kMaxStartHeadingSdRad] rad: the one
/// check of a start's uncertainty, for predictions, the detector and the repeated-runs analysis.
FORESIGHT_API void require_start_uncertainty(double position_sd_m, double heading_sd_rad);

/// Throws FieldError unless the request is usable: finite starts (others too), horizon in (0, 3600]
/// s, samples in [1, 1000000], threads in [0, 1024], start uncertainties finite, position sd in [0,
/// 0.1] m and heading sd in [0, pi] rad, t0_s in [0, 1e9] s.
FORESIGHT_API void validate(const PredictionRequest& request);

/// Throws FieldError("start", the simulator's reason) unless `simulator` can start the swarm of
/// `request` (Simulator::check_swarm_start: each robot inside the arena, no two overlapping;
/// "robot J" is the request's J-th robot, `start` the first, then `others`). A robot alone is
/// left to predict()'s own check (check_start's InputError).
FORESIGHT_API void require_swarm_start(const Simulator& simulator,
                                       const PredictionRequest& request);

/// Runs request.samples rollouts of `simulator` (of the whole swarm for a swarm request:
/// Simulator::swarm_rollouts); rollout i uses random stream i of the seed and the work is split
/// over threads so that the result is bit-identical for any thread count. Throws InputError for
/// a bad request or a start the simulator refuses (check_start, check_swarm_start).
FORESIGHT_API Prediction predict(const Simulator& simulator, const PredictionRequest& request);

/// Mean and sample covariance of the positions of `poses` (n - 1 denominator), summed in index
/// order; the covariance is zero for fewer than two poses.
FORESIGHT_API void position_statistics(const std::vector<Pose2>& poses,
                                       std::array<double, 2>& mean_m,
                                       std::array<std::array<double, 2>, 2>& cov_m2);

/// The median of the positions of `poses`, per coordinate (the mean of the middle two for an
/// even count); zeros for none.
FORESIGHT_API std::array<double, 2> median_position(const std::vector<Pose2>& poses);

/// The number of threads a request with `threads` (0: all cores) uses for `samples` rollouts.
FORESIGHT_API int resolve_threads(int threads, int samples);

}  // namespace foresight
