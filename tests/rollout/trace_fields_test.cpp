// A one-rollout trace is made once (rollout_trace) and described once (trace_fields): the CSV of
// simulate --out holds the table's columns and the trace's values, and synthesize_run records
// the same rollout.
#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "foresight/rollout/simulator.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "sim/synthetic_run.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

TEST(TraceFields, SimulatesCsvIsTheTablesColumnsWithTheTracesValues) {
  const test::ScratchDir dir;
  const std::string csv = dir.file("trace.csv");
  const test::CommandResult r = test::run_foresight(
      "simulate --pose 0.1,-0.1,30 --duration 2 --seed 3 --out " + test::quoted(csv));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Pose2 start{0.1, -0.1, 30.0 * M_PI / 180.0};
  const std::vector<TraceRow> trace =
      rollout_trace(*make_simulator(load_scene(SceneFiles{})), start, 2.0, 3);
  ASSERT_EQ(trace.size(), 200u);
  std::istringstream lines(test::read_file(csv));
  std::string line;
  std::getline(lines, line);
  std::vector<std::string> names;
  for (const TraceField& f : trace_fields()) names.emplace_back(f.name);
  EXPECT_EQ(test::split_fields(line), names);
  std::getline(lines, line);  // the start: t and the pose only
  std::vector<std::string> first = test::split_fields(line);
  ASSERT_EQ(first.size(), names.size());
  for (std::size_t c = 0; c < names.size(); ++c)
    EXPECT_EQ(first[c].empty(), !trace_fields()[c].at_start) << names[c];
  std::size_t k = 0;
  for (; std::getline(lines, line); ++k) {
    ASSERT_LT(k, trace.size());
    const std::vector<std::string> cells = test::split_fields(line);
    ASSERT_EQ(cells.size(), names.size());
    for (std::size_t c = 0; c < names.size(); ++c) {
      const double v = trace_fields()[c].value(trace[k]);
      EXPECT_NEAR(std::strtod(cells[c].c_str(), nullptr), v, 1e-9 * (1.0 + std::abs(v)))
          << names[c] << " row " << k;
    }
  }
  EXPECT_EQ(k, trace.size());

  SyntheticRunRequest request;
  request.start = start;
  request.duration_s = 2.0;
  request.seed = 3;
  const SyntheticRun run = synthesize_run(load_scene(SceneFiles{}), request);
  ASSERT_EQ(run.trace.size(), trace.size());
  EXPECT_EQ(test::double_bits(run.trace.back().pose.x_m), test::double_bits(trace.back().pose.x_m));
}

TEST(TraceFields, ASwarmsCsvIsEachRobotsTraceInTurnAfterItsName) {
  const auto simulator = make_simulator(load_scene(SceneFiles{}));
  const std::vector<Pose2> starts{{0.1, -0.1, 0.5}, {-0.2, 0.15, -2.0}};
  const std::vector<std::vector<TraceRow>> traces{rollout_trace(*simulator, starts[0], 0.5, 3),
                                                  rollout_trace(*simulator, starts[1], 0.3, 4)};
  const std::vector<std::string> lines = test::lines_of(swarm_trace_csv(starts, traces));
  std::vector<std::string> expected;
  for (std::size_t j = 0; j < starts.size(); ++j) {
    const std::vector<std::string> alone = test::lines_of(trace_csv(starts[j], traces[j]));
    if (j == 0) expected.push_back("robot," + alone.front());
    for (std::size_t k = 1; k < alone.size(); ++k)
      expected.push_back(std::string(j == 0 ? "epuck1," : "epuck2,") + alone[k]);
  }
  EXPECT_EQ(lines, expected);
  EXPECT_EQ(lines.size(), 1u + 51u + 31u);  // the header, then each robot's start and steps
}

}  // namespace
}  // namespace foresight
