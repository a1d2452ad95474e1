// `foresight simulate`: one rollout, optionally its whole trace as CSV, and recorded as a
// synthetic labelled run (a Motive tracking export and an on-board log; sim/synthetic_run.hpp).
#include <cstdio>
#include <utility>

#include "cli/verbs.hpp"
#include "foresight/control/fault.hpp"
#include "foresight/core/error.hpp"
#include "foresight/predict/predictor.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "io/atomic_file.hpp"
#include "sim/synthetic_run.hpp"

namespace foresight::cli {
namespace {
namespace simulate_verb {

struct SimulateOptions {
  CommonOptions common;
  std::vector<std::string> poses;
  double duration_s = 10.0;
  std::vector<std::string> faults;
  std::string out_csv;
  std::string tracking_out;
  std::string onboard_out;
  double tracking_rate_hz = 120.0;
  double dropout_rate = 0.0;
};

/// The take name of a tracking export written to `path`: its file name without the
/// `.tracking.csv` (or `.csv`) ending, as the recorded runs are named.
std::string take_name_of(const std::string& path) {
  std::string name = path.substr(path.find_last_of('/') + 1);
  for (const std::string ending : {".tracking.csv", ".csv"}) {
    if (name.size() > ending.size() &&
        name.compare(name.size() - ending.size(), ending.size(), ending) == 0) {
      name.resize(name.size() - ending.size());
      break;
    }
  }
  return name;
}

/// `simulate` of a swarm (several --pose): the robots simulated together, their traces in one
/// CSV (swarm_trace_csv) and each robot's final pose.
void run_swarm(const SimulateOptions& o, const PredictionRequest& request,
               const std::vector<Pose2>& poses, const Scene& scene) {
  for (const auto& [flag, file] :
       {std::pair{"--tracking-out", &o.tracking_out}, std::pair{"--onboard-out", &o.onboard_out}})
    if (!file->empty())
      throw InputError(std::string(flag) + ": a swarm's run (several --pose) is not recorded; " +
                       "record one robot (one --pose)");
  const auto simulator = make_simulator(scene);
  require_swarm_start(*simulator, request);
  const std::vector<std::vector<TraceRow>> traces =
      swarm_rollout_trace(*simulator, poses, o.duration_s, o.common.seed);
  if (!o.out_csv.empty()) write_file_atomically(o.out_csv, swarm_trace_csv(poses, traces));
  const auto final_pose = [&](std::size_t j) {
    return traces[j].empty() ? poses[j] : traces[j].back().pose;
  };
  const double duration_s = double(traces.front().size()) * kControlPeriodS;
  if (o.common.json) {
    nlohmann::json j = settings_json(o.common, scene);
    j["start"] = pose_json(poses.front());
    j["final_pose"] = pose_json(final_pose(0));
    j["robots"] = nlohmann::json::array();
    for (std::size_t k = 0; k < poses.size(); ++k)
      j["robots"].push_back({{"robot", swarm_robot_name(static_cast<int>(k))},
                             {"start", pose_json(poses[k])},
                             {"final_pose", pose_json(final_pose(k))}});
    j["duration_s"] = duration_s;
    j["fidelity"] = scene.fidelity.name;
    print_json(j);
  } else {
    std::printf("after %.2f s:\n", duration_s);
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const Pose2 end = final_pose(k);
      std::printf("  %s: x = %.4f m, y = %.4f m, heading %.1f deg\n",
                  swarm_robot_name(static_cast<int>(k)).c_str(), end.x_m, end.y_m,
                  end.theta_rad * 180.0 / M_PI);
    }
  }
}

void run(const SimulateOptions& o) {
  // Distinct from each other and the inputs: require_distinct_outputs (note_flag_inputs).
  for (const std::string* out : {&o.out_csv, &o.tracking_out, &o.onboard_out})
    if (!out->empty()) require_writable(*out);
  const std::vector<Pose2> poses = parse_poses(o.poses, "--pose");
  PredictionRequest request;  // one rollout: the same validation as a prediction of one sample
  request.start = poses.front();
  request.others.assign(poses.begin() + 1, poses.end());
  request.horizon_s = o.duration_s;
  request.samples = 1;
  validate(request);
  Scene scene = load_scene(o.common);
  scene.faults = parse_faults(o.faults);
  require_fault_robots(scene.faults, static_cast<int>(poses.size()));
  if (poses.size() > 1) {
    run_swarm(o, request, poses, scene);
    return;
  }
  const bool record = !o.tracking_out.empty() || !o.onboard_out.empty();
  SyntheticRun run;
  if (record) {
    // The run as the testbed would have recorded it: the same rollout, then its recording.
    SyntheticRunRequest r;
    r.start = request.start;
    r.duration_s = o.duration_s;
    r.seed = o.common.seed;
    r.tracking_rate_hz = o.tracking_rate_hz;
    r.dropout_rate = o.dropout_rate;
    if (!o.tracking_out.empty()) r.take_name = take_name_of(o.tracking_out);
    run = synthesize_run(scene, r);
  } else {
    run.trace = rollout_trace(*make_simulator(scene), request.start, o.duration_s, o.common.seed);
  }
  const std::vector<TraceRow>& trace = run.trace;
  const std::int64_t steps = static_cast<std::int64_t>(trace.size());
  const Pose2 end = trace.empty() ? request.start : trace.back().pose;
  StagedOutputs outputs;  // the trace and the run's files appear together or not at all
  if (!o.out_csv.empty()) outputs.file(o.out_csv, trace_csv(request.start, trace));
  if (!o.tracking_out.empty()) outputs.file(o.tracking_out, format_motive_csv(run.tracking));
  if (!o.onboard_out.empty()) outputs.file(o.onboard_out, format_onboard_log(run.onboard));
  outputs.commit();
  if (o.common.json) {
    nlohmann::json j = settings_json(o.common, scene);
    j["start"] = pose_json(request.start);
    j["final_pose"] = pose_json(end);
    j["duration_s"] = double(steps) * kControlPeriodS;
    j["fidelity"] = scene.fidelity.name;
    if (!o.tracking_out.empty()) {
      const TrackedBody& robot = run.tracking.bodies.back();
      j["tracking"] = {{"file", o.tracking_out},
                       {"body", robot.name},
                       {"rate_hz", o.tracking_rate_hz},
                       {"frames", robot.samples.size()},
                       {"valid_frames", robot.valid_count()},
                       {"dropout_rate", o.dropout_rate}};
    }
    if (!o.onboard_out.empty())
      j["onboard"] = {{"file", o.onboard_out}, {"rows", run.onboard.size()}};
    print_json(j);
  } else {
    std::printf("after %.2f s: x = %.4f m, y = %.4f m, heading %.1f deg\n",
                double(steps) * kControlPeriodS, end.x_m, end.y_m, end.theta_rad * 180.0 / M_PI);
  }
}

void add_simulate_verb(CLI::App& app) {
  auto [cmd, o] = add_model_verb<SimulateOptions>(
      app, "simulate",
      "one rollout of the controller in the simulated robot (or robots of a swarm)", run);
  add_start_flags(*cmd, o->poses, "start pose", o->faults, "a faulty robot, e.g. left=0.85@60");
  cmd->add_option("--duration", o->duration_s, "simulated time (s)")->capture_default_str();
  add_output_flags(*cmd, o->out_csv,
                   "write the trace (pose, readings, commands) to FILE.csv; a swarm's with a first "
                   "column robot (epuck1, ...)");
  cmd->add_option("--tracking-out", o->tracking_out,
                  "record the run as a Motive tracking export RUN.tracking.csv (body epuck; the "
                  "calibration's pivot and tracking noise)");
  cmd->add_option("--onboard-out", o->onboard_out,
                  "record the robot's on-board log RUN.onboard.csv (readings and commands)");
  cmd->add_option("--tracking-rate", o->tracking_rate_hz, "frame rate of --tracking-out (Hz)")
      ->capture_default_str();
  cmd->add_option("--dropout", o->dropout_rate,
                  "chance that a frame of --tracking-out misses the robot (empty cells)")
      ->capture_default_str();
}

const bool kRegistered = register_verb(10, add_simulate_verb);

}  // namespace simulate_verb
}  // namespace

}  // namespace foresight::cli
