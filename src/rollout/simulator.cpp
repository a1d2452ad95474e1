#include "foresight/rollout/simulator.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "foresight/control/fault.hpp"
#include "foresight/core/error.hpp"
#include "rollout/swarm_start.hpp"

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

namespace {
bool alone(const SwarmStart& start) { return start.robots.size() == 1 && start.replayed.empty(); }

[[noreturn]] void refuse_swarm() {
  throw InputError("this simulator simulates one robot alone, not a swarm");
}

std::string robot_name(std::size_t j) { return "robot " + std::to_string(j + 1); }
}  // namespace

void Simulator::swarm_rollout(const SwarmStart& start, std::int64_t control_steps,
                              std::uint64_t seed, std::uint64_t stream, Pose2* out,
                              std::vector<std::vector<TraceRow>>* traces) const {
  if (!alone(start)) refuse_swarm();
  if (traces != nullptr) traces->assign(1, {});
  out[0] = rollout(start.robots[0], control_steps, seed, stream,
                   traces != nullptr ? &(*traces)[0] : nullptr);
}

void Simulator::swarm_rollouts(const SwarmStart& start, std::int64_t control_steps,
                               std::uint64_t seed, std::uint64_t first_stream, int count,
                               Pose2* out) const {
  const std::size_t robots = start.robots.size();
  for (int i = 0; i < count; ++i)
    swarm_rollout(start, control_steps, seed, first_stream + std::uint64_t(i),
                  out + std::size_t(i) * robots, nullptr);
}

void Simulator::check_swarm_start(const SwarmStart& start) const {
  if (start.robots.empty()) throw InputError("a swarm needs at least one robot");
  if (!alone(start)) refuse_swarm();
  check_start(start.robots[0].pose);
}

void require_swarm_layout(const Simulator& simulator, const SwarmStart& start,
                          double body_radius_m) {
  if (start.robots.empty()) throw InputError("a swarm needs at least one robot");
  std::vector<Pose2> at;  // every robot's first pose: the simulated ones, then the replayed
  for (std::size_t j = 0; j < start.robots.size(); ++j) {
    const StartPose& r = start.robots[j];
    if (r.t0_s != start.robots[0].t0_s || r.moving != start.robots[0].moving)
      throw InputError(robot_name(j) + " starts at another run time or motion than robot 1");
    at.push_back(r.pose);
  }
  for (const ReplayedRobot& r : start.replayed) {
    if (r.poses.empty()) throw InputError(robot_name(at.size()) + " has an empty path");
    for (const Pose2& p : r.poses)
      if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m) || !std::isfinite(p.theta_rad))
        throw InputError(robot_name(at.size()) + "'s path has a pose that is not finite");
    at.push_back(r.poses.front());
  }
  for (std::size_t j = 0; j < at.size(); ++j) {
    try {
      simulator.check_start(at[j]);
    } catch (const InputError& e) {
      throw InputError(robot_name(j) + ": " + e.what());
    }
  }
  const double apart_m = 2.0 * body_radius_m - 1e-9;
  for (std::size_t j = 0; j < at.size(); ++j)
    for (std::size_t i = j + 1; i < at.size(); ++i)
      if (std::hypot(at[i].x_m - at[j].x_m, at[i].y_m - at[j].y_m) < apart_m) {
        std::ostringstream s;
        s << robot_name(j) << " at (" << at[j].x_m << ", " << at[j].y_m << ") m and "
          << robot_name(i) << " at (" << at[i].x_m << ", " << at[i].y_m
          << ") m overlap: their centres must be at least " << 2.0 * body_radius_m << " m apart";
        throw InputError(s.str());
      }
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

namespace {
/// Writes trace_fields()' header to `s`, after `before` (a column of its own, or "").
void trace_header(std::ostream& s, const std::string& before) {
  const char* comma = "";
  if (!before.empty()) {
    s << before;
    comma = ",";
  }
  for (const TraceField& f : trace_fields()) {
    s << comma << f.name;
    comma = ",";
  }
  s << "\n";
}

/// Writes the start row (`start`, t = 0, the rest blank) and one row per step of `trace`, each
/// after `label` (a first cell, or "" for none).
void trace_rows(std::ostream& s, const std::string& label, const Pose2& start,
                const std::vector<TraceRow>& trace) {
  const auto row = [&](const TraceRow& r, bool first) {
    const char* comma = "";
    if (!label.empty()) {
      s << label;
      comma = ",";
    }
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
  TraceRow at_start;
  at_start.pose = start;
  row(at_start, true);
  for (const TraceRow& r : trace) row(r, false);
}
}  // namespace

std::string trace_csv(const Pose2& start, const std::vector<TraceRow>& trace) {
  std::ostringstream s;
  s.precision(10);
  trace_header(s, "");
  trace_rows(s, "", start, trace);
  return s.str();
}

std::vector<std::vector<TraceRow>> swarm_rollout_trace(const Simulator& simulator,
                                                       const std::vector<Pose2>& starts,
                                                       double duration_s, std::uint64_t seed) {
  SwarmStart start;
  for (const Pose2& p : starts) start.robots.emplace_back(p);
  simulator.check_swarm_start(start);
  const std::int64_t steps = std::llround(duration_s / kControlPeriodS);
  std::vector<Pose2> end(starts.size());
  std::vector<std::vector<TraceRow>> traces;
  simulator.swarm_rollout(start, steps, seed, 0, end.data(), &traces);
  return traces;
}

std::string swarm_trace_csv(const std::vector<Pose2>& starts,
                            const std::vector<std::vector<TraceRow>>& traces) {
  if (starts.size() != traces.size())
    throw std::invalid_argument("swarm_trace_csv: one start a trace");
  std::ostringstream s;
  s.precision(10);
  trace_header(s, "robot");
  for (std::size_t j = 0; j < traces.size(); ++j)
    trace_rows(s, swarm_robot_name(static_cast<int>(j)), starts[j], traces[j]);
  return s.str();
}

}  // namespace foresight
