#include "foresight/rollout/simulator.hpp"

#include <cmath>
#include <sstream>

namespace foresight {
namespace {

template <int k>
double reading(const TraceRow& r) {
  return r.ir[k];
}

std::vector<TraceField> make_trace_fields() {
  using R = TraceRow;
  // clang-format off
  return {
      {"t_s", "s", "t_s", -1, false, true, [](const R& r) { return double(r.step) * kControlPeriodS; }},
      {"x_m", "m", "pose", 0, false, true, [](const R& r) { return r.pose.x_m; }},
      {"y_m", "m", "pose", 1, false, true, [](const R& r) { return r.pose.y_m; }},
      {"theta_rad", "rad", "pose", 2, false, true, [](const R& r) { return r.pose.theta_rad; }},
      {"ir0", "1", "ir", 0, true, false, reading<0>},
      {"ir1", "1", "ir", 1, true, false, reading<1>},
      {"ir2", "1", "ir", 2, true, false, reading<2>},
      {"ir3", "1", "ir", 3, true, false, reading<3>},
      {"ir4", "1", "ir", 4, true, false, reading<4>},
      {"ir5", "1", "ir", 5, true, false, reading<5>},
      {"ir6", "1", "ir", 6, true, false, reading<6>},
      {"ir7", "1", "ir", 7, true, false, reading<7>},
      {"left_steps_s", "steps/s", "command_steps_s", 0, true, false,
       [](const R& r) { return double(r.command.left_steps_s); }},
      {"right_steps_s", "steps/s", "command_steps_s", 1, true, false,
       [](const R& r) { return double(r.command.right_steps_s); }},
  };
  // clang-format on
}

}  // namespace

void Simulator::rollouts(const StartPose& start, std::int64_t control_steps, std::uint64_t seed,
                         std::uint64_t first_stream, int count, Pose2* out) const {
  for (int i = 0; i < count; ++i)
    out[i] = rollout(start, control_steps, seed, first_stream + std::uint64_t(i), nullptr);
}

std::vector<TraceRow> rollout_trace(const Simulator& simulator, const Pose2& start,
                                    double duration_s, std::uint64_t seed) {
  simulator.check_start(start);
  const std::int64_t steps = std::llround(duration_s / kControlPeriodS);
  std::vector<TraceRow> trace;
  trace.reserve(static_cast<std::size_t>(steps));
  simulator.rollout(start, steps, seed, 0, &trace);
  return trace;
}

const std::vector<TraceField>& trace_fields() {
  static const std::vector<TraceField> fields = make_trace_fields();
  return fields;
}

std::string trace_csv(const Pose2& start, const std::vector<TraceRow>& trace) {
  std::ostringstream s;
  s.precision(10);
  const auto row = [&](const TraceRow& r, bool first) {
    const char* comma = "";
    for (const TraceField& f : trace_fields()) {
      s << comma;
      comma = ",";
      if (first && !f.at_start) continue;
      if (f.integer)
        s << std::llround(f.value(r));
      else
        s << f.value(r);
    }
    s << "\n";
  };
  const char* comma = "";
  for (const TraceField& f : trace_fields()) {
    s << comma << f.name;
    comma = ",";
  }
  s << "\n";
  TraceRow at_start;
  at_start.pose = start;
  row(at_start, true);
  for (const TraceRow& r : trace) row(r, false);
  return s.str();
}

}  // namespace foresight
