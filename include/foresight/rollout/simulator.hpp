#pragma once
/// \file A simulator runs rollouts of a scene: the controller in the loop, from a start pose.
#include <cstdint>
#include <string>
#include <vector>

#include "foresight/core/pose.hpp"
#include "foresight/core/robot_io.hpp"
#include "foresight/export.hpp"
#include "foresight/model/scene.hpp"

namespace foresight {

/// The state of a rollout after one control step: what it read, commanded and where it is.
struct TraceRow {
  std::int64_t step = 0;   ///< control step index k; time is k * 10 ms after the start
  Pose2 pose;              ///< pose after the step
  ProximityReadings ir{};  ///< readings the controller used at the step
  WheelCommand command;    ///< commands it gave: after a fault's scale and bias, which the robot
                           ///< gives and logs (a stuck wheel ignores its command)
};

/// Where rollouts start: a pose, and how uncertain it is. Each rollout draws its own start from
/// N(pose, diag(position_sd^2, position_sd^2, heading_sd^2)) (rollout_draw.hpp); with both
/// uncertainties 0 every rollout starts at the pose itself. A robot tracked in the middle of a
/// run is already driving: `moving` starts its wheels at the speeds its first command asks
/// for (as if it had been driving so for longer than the motor lag), else they start at rest.
/// `t0_s` is the run time at which the rollout starts: the scene's faults have onsets in run
/// time, so a rollout started at t0_s = 50 of a run with a fault at 60 s has it from its 10th
/// second (control step 1000).
struct StartPose {
  StartPose(const Pose2& p) : pose(p) {}  // NOLINT(google-explicit-constructor): a sure start
  StartPose(double x_m, double y_m, double theta_rad) : pose{x_m, y_m, theta_rad} {}
  StartPose(const Pose2& p, double position_sd, double heading_sd)
      : pose(p), position_sd_m(position_sd), heading_sd_rad(heading_sd) {}
  Pose2 pose;
  double position_sd_m = 0.0;
  double heading_sd_rad = 0.0;
  bool moving = false;
  double t0_s = 0.0;
};

/// The noise streams of robot j of a swarm: rollout stream s gives robot j stream
/// s + j * kRobotStreamStride of the seed (and that stream's side, tail and fault streams), so
/// that robot 0 draws what a robot alone draws, and no robot's draws depend on another's.
inline constexpr std::uint64_t kRobotStreamStride = std::uint64_t(1) << 40;

/// A robot of a swarm that is not simulated but moves along a given path (a tracked neighbour:
/// `detect --swarm --neighbours replayed`): the simulated robots' sensors see its shell and they
/// are pushed out of it; it is not pushed, senses nothing and has no noise.
struct ReplayedRobot {
  /// poses[k]: its pose at the start of control step k (k = 0: the rollouts' start); past the
  /// last it holds the last. Not empty.
  std::vector<Pose2> poses;
};

/// Where a swarm's rollouts start: robot j (0, 1, ...) starts from robots[j] (each draws its own
/// start, StartPose), draws from its own streams (kRobotStreamStride) and has the scene's faults
/// that name it or none (Faults::of_robot); every robot's t0_s and moving are robots[0]'s. The
/// replayed robots move along their paths. One robot and none replayed is a robot alone.
struct SwarmStart {
  std::vector<StartPose> robots;
  std::vector<ReplayedRobot> replayed;
};

/// Runs rollouts of one scene. Implementations hold only const data and are safe to call from
/// many threads at once; each call owns its mutable state.
class FORESIGHT_API Simulator {
 public:
  virtual ~Simulator() = default;

  /// Simulates `control_steps` control steps (10 ms each) from `start`, drawing its noise from
  /// stream `stream` of `seed`, and returns the final pose. When `trace` is not null, appends
  /// one row per control step. The same arguments give the same bits.
  virtual Pose2 rollout(const StartPose& start, std::int64_t control_steps, std::uint64_t seed,
                        std::uint64_t stream, std::vector<TraceRow>* trace) const = 0;

  /// The endpoints of `count` rollouts from `start`, rollout i (0 <= i < count) with stream
  /// first_stream + i, into out[i]: the bits of rollout(start, control_steps, seed, stream,
  /// nullptr) each. Simulators may run several at once; this one runs them one by one.
  virtual void rollouts(const StartPose& start, std::int64_t control_steps, std::uint64_t seed,
                        std::uint64_t first_stream, int count, Pose2* out) const;

  /// Throws InputError unless a robot can start at `pose` (its body inside the arena).
  virtual void check_start(const Pose2& pose) const = 0;

  /// Simulates the robots of `start` together for `control_steps` control steps, rollout stream
  /// `stream` of `seed`: robot j's final pose into out[j] (j < start.robots.size()). Each
  /// robot's sensors see the walls, the obstacles and every other robot's shell (simulated or
  /// replayed), and robots that touch push each other (a replayed robot is not pushed); they
  /// never overlap. When `traces` is not null it is resized to one trace per simulated robot,
  /// each with one row per control step. One robot and none replayed gives the bits of
  /// rollout(start.robots[0], ...), and a robot's result does not depend on the order of the
  /// others. The default simulates a robot alone and refuses a swarm (InputError).
  virtual void swarm_rollout(const SwarmStart& start, std::int64_t control_steps,
                             std::uint64_t seed, std::uint64_t stream, Pose2* out,
                             std::vector<std::vector<TraceRow>>* traces) const;

  /// `count` swarm rollouts, rollout i (stream first_stream + i) into out[i * R + j] for robot j
  /// of R: the bits of swarm_rollout each. This one runs them one by one.
  virtual void swarm_rollouts(const SwarmStart& start, std::int64_t control_steps,
                              std::uint64_t seed, std::uint64_t first_stream, int count,
                              Pose2* out) const;

  /// Throws InputError unless the swarm can start as `start` says: at least one robot, each
  /// robot's start accepted by check_start, the same t0_s and moving for all, no replayed path
  /// empty or with a pose that is not finite, and no two robots (simulated, or replayed at
  /// their first pose) whose bodies overlap. The message names them as "robot J" (1-based,
  /// the simulated robots first, then the replayed ones). The default takes a robot alone
  /// (check_start) and refuses a swarm.
  virtual void check_swarm_start(const SwarmStart& start) const;
};

/// The trace of one rollout of `duration_s` (rounded to whole control steps) from `start` at
/// rest, stream 0 of `seed`: one row per control step. Throws InputError for a start the
/// simulator refuses (check_start).
FORESIGHT_API std::vector<TraceRow> rollout_trace(const Simulator& simulator, const Pose2& start,
                                                  double duration_s, std::uint64_t seed);

/// The traces of one swarm rollout of `duration_s` (rounded to whole control steps): robot j
/// starts at rest from starts[j] (no start uncertainty), stream 0 of `seed`
/// (Simulator::swarm_rollout); trace j holds robot j's rows, one per control step. One start
/// gives rollout_trace's trace. Throws InputError for starts the simulator refuses
/// (check_swarm_start, which names the robots "robot J", 1-based).
FORESIGHT_API std::vector<std::vector<TraceRow>> swarm_rollout_trace(
    const Simulator& simulator, const std::vector<Pose2>& starts, double duration_s,
    std::uint64_t seed);

/// One column of a trace, described once for its writers: the CSV of `simulate --out`
/// (trace_csv) and the Python module's simulate arrays.
struct TraceField {
  const char* name;   ///< the CSV column
  const char* unit;   ///< "s", "m", "rad", "1" (a raw reading), "steps/s"
  const char* array;  ///< the Python array holding it: t_s, pose, ir, command_steps_s
  int column;         ///< its column there (-1: the array is one column)
  bool integer;       ///< a reading or a command, written as an integer
  bool at_start;      ///< the trace's first row (the start, t = 0) holds it
  double (*value)(const TraceRow&);  ///< its value in a row (time: step * 10 ms)
};

/// The trace's columns, in CSV order: t_s, the pose, the 8 readings, the 2 commands.
FORESIGHT_API const std::vector<TraceField>& trace_fields();

/// The trace as CSV: the start row (t = 0, `start`, the rest blank), then one row per step;
/// numbers with 10 significant digits.
FORESIGHT_API std::string trace_csv(const Pose2& start, const std::vector<TraceRow>& trace);

/// A swarm's traces as one CSV: a first column `robot` (swarm_robot_name: epuck1, epuck2, ...
/// for traces[0], traces[1], ...), then trace_csv's columns; robot j's rows (its start row from
/// starts[j], then its steps) follow robot j - 1's. starts and traces have one entry a robot.
FORESIGHT_API std::string swarm_trace_csv(const std::vector<Pose2>& starts,
                                          const std::vector<std::vector<TraceRow>>& traces);

}  // namespace foresight
