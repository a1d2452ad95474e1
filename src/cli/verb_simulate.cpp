// `foresight simulate`: one rollout, optionally its whole trace as CSV.
#include <cstdio>
#include <sstream>

#include "cli/verbs.hpp"
#include "foresight/core/error.hpp"
#include "foresight/io/atomic_file.hpp"
#include "foresight/predict/predictor.hpp"
#include "foresight/sim/make_simulator.hpp"

namespace foresight::cli {
namespace {
namespace simulate_verb {

struct SimulateOptions {
  CommonOptions common;
  std::string pose;
  double duration_s = 10.0;
  std::vector<std::string> faults;
  std::string out_csv;
};

std::string trace_csv(const Pose2& start, const std::vector<TraceRow>& trace) {
  std::ostringstream s;
  s.precision(10);
  s << "t_s,x_m,y_m,theta_rad,ir0,ir1,ir2,ir3,ir4,ir5,ir6,ir7,left_steps_s,right_steps_s\n";
  s << 0.0 << "," << start.x_m << "," << start.y_m << "," << start.theta_rad << ",,,,,,,,,,\n";
  for (const TraceRow& r : trace) {
    s << double(r.step) * kControlPeriodS << "," << r.pose.x_m << "," << r.pose.y_m << ","
      << r.pose.theta_rad;
    for (int v : r.ir) s << "," << v;
    s << "," << r.command.left_steps_s << "," << r.command.right_steps_s << "\n";
  }
  return s.str();
}

void run(const SimulateOptions& o) {
  if (!o.out_csv.empty()) require_writable(o.out_csv);
  PredictionRequest request;  // one rollout: the same validation as a prediction of one sample
  request.start = parse_pose(o.pose, "--pose");
  request.horizon_s = o.duration_s;
  request.samples = 1;
  validate(request);
  Scene scene = load_scene(o.common);
  scene.faults = parse_faults(o.faults);
  const auto simulator = make_simulator(scene);
  simulator->check_start(request.start);
  const std::int64_t steps = std::llround(o.duration_s / kControlPeriodS);
  std::vector<TraceRow> trace;
  trace.reserve(static_cast<std::size_t>(steps));
  const Pose2 end = simulator->rollout(request.start, steps, o.common.seed, 0, &trace);
  if (!o.out_csv.empty()) write_file_atomically(o.out_csv, trace_csv(request.start, trace));
  if (o.common.json) {
    nlohmann::json j = settings_json(o.common, scene);
    j["start"] = {request.start.x_m, request.start.y_m, request.start.theta_rad};
    j["final_pose"] = {end.x_m, end.y_m, end.theta_rad};
    j["duration_s"] = double(steps) * kControlPeriodS;
    j["fidelity"] = scene.fidelity.name;
    print_json(j);
  } else {
    std::printf("after %.2f s: x = %.4f m, y = %.4f m, heading %.1f deg\n",
                double(steps) * kControlPeriodS, end.x_m, end.y_m, end.theta_rad * 180.0 / M_PI);
  }
}

void add_simulate_verb(CLI::App& app) {
  auto [cmd, o] = add_model_verb<SimulateOptions>(
      app, "simulate", "one rollout of the controller in the simulated robot", run);
  add_start_flags(*cmd, o->pose, "start pose", o->faults, "a faulty robot, e.g. left=0.85@60");
  cmd->add_option("--duration", o->duration_s, "simulated time (s)")->capture_default_str();
  add_output_flags(*cmd, o->out_csv, "write the trace (pose, readings, commands) to FILE.csv");
}

const bool kRegistered = register_verb(10, add_simulate_verb);

}  // namespace simulate_verb
}  // namespace

}  // namespace foresight::cli
