// detect --swarm on the command line: bad input refused (one line naming the flag, exit 2,
// nothing written), --body all leaving a static body out, the body column of the table and the
// CSV, and detect --follow --swarm streaming the windows of detect --swarm bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_support.hpp"
#include "track/body_stream.hpp"

namespace foresight {
namespace {
// Its own names: the test files are compiled together (unity build).
namespace swarm_detect_cli_test {

using nlohmann::json;
using test::BadCase;
using test::quoted;

/// 20 s of frame lines at 20 Hz: two robots driving slowly (r1 along +x, r2 along +y) and a
/// static marker set `arena` that only jitters by a tenth of a millimetre.
std::string two_robots_and_a_marker() {
  std::string s = std::string(kFrameLinesHeader) + "\n";
  for (int i = 0; i <= 400; ++i) {
    const double t = 0.05 * i;
    char b[300];
    std::snprintf(b, sizeof b,
                  "%.2f,arena,%.4f,0,0\n%.2f,r1,%.6f,0.1,0\n%.2f,r2,0.1,%.6f,1.5707963267948966\n",
                  t, i % 2 == 0 ? 1e-4 : 0.0, t, -0.15 + 0.01 * t, t, -0.2 + 0.01 * t);
    s += b;
  }
  return s;
}

class SwarmBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(SwarmBadInput, ExitsTwoWithOneLineNamingTheFlagAndNoOutputFile) {
  test::ScratchDir dir;
  dir.write("swarm.csv", two_robots_and_a_marker());
  dir.write("poses.csv", "t_s,x_m,y_m,theta_rad\n0,0,0,0\n1,0.01,0,0\n");
  test::expect_bad_input_refused(dir, GetParam().args, GetParam().fragment);
}

INSTANTIATE_TEST_SUITE_P(
    DetectSwarm, SwarmBadInput,
    ::testing::Values(
        BadCase{"detect --tracking DIR/swarm.csv --swarm --body r1 --body r1",
                "--body: 'r1' is named twice"},
        BadCase{"detect --tracking DIR/swarm.csv --swarm --body r1 --body ghost",
                "--body: 'ghost' has no tracked frame"},
        BadCase{"detect --tracking DIR/swarm.csv --swarm --body r1 --neighbours sideways",
                "--neighbours: must be replayed or simulated, got 'sideways'"},
        BadCase{"detect --tracking DIR/swarm.csv --body r1 --neighbours simulated",
                "--neighbours: is for a swarm"},
        BadCase{"detect --tracking DIR/swarm.csv --swarm --body all --body r1", "--body all"},
        BadCase{"detect --tracking - --swarm --body all", "--body all: with --swarm reads"},
        BadCase{"detect --tracking DIR/swarm.csv --body r1 --body r2",
                "--body: detect watches one body"},
        BadCase{"detect --tracking DIR/poses.csv --swarm --body r1 --body r2",
                "a pose CSV holds one body"},
        BadCase{"detect --tracking DIR/swarm.csv --swarm --body r1 --period 0", "--period"}));

TEST(SwarmDetectCli, FollowRefusesBodyAllAndABadNeighbourModelBeforeReading) {
  test::ScratchDir dir;
  const std::string path = dir.write("swarm.csv", two_robots_and_a_marker());
  test::expect_refused(
      test::run_foresight("detect --follow --swarm --tracking " + quoted(path) + " --body all"),
      "--body all: --follow --swarm needs its robots named");
  test::expect_refused(test::run_foresight("detect --follow --swarm --tracking " + quoted(path) +
                                           " --body r1 --neighbours none"),
                       "--neighbours");
}

TEST(SwarmDetectCli, BodyAllLeavesAStaticMarkerSetOutAndTheTableAndCsvNameEachBody) {
  test::ScratchDir dir;
  // The marker and r1 (which drives 20 cm): --body all takes r1 alone, a swarm of one (which
  // every simulator takes), and leaves the marker out.
  std::string one_robot;
  {
    std::istringstream in(two_robots_and_a_marker());
    for (std::string line; std::getline(in, line);)
      if (line.find(",r2,") == std::string::npos) one_robot += line + "\n";
  }
  const std::string path = dir.write("swarm.csv", one_robot);
  const std::string csv = dir.file("w.csv");
  const test::CommandResult r = test::run_foresight("detect --tracking " + quoted(path) +
                                                    " --swarm --body all --samples 10 --period 5 "
                                                    "--json --out " +
                                                    quoted(csv));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("'arena' is left out"), std::string::npos) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j.at("bodies").size(), 1u);
  EXPECT_EQ(j["bodies"][0]["body"], "r1");
  EXPECT_EQ(j["neighbours"], "replayed");
  EXPECT_EQ(j["bodies"][0]["windows"].size(), 4u);
  // The windows of detect on that body alone.
  const test::CommandResult alone = test::run_foresight(
      "detect --tracking " + quoted(path) + " --body r1 --samples 10 --period 5 --json");
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  const json a = json::parse(alone.out).at("windows");
  ASSERT_EQ(a.size(), 4u);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (const auto& [key, value] : a[i].items())
      EXPECT_EQ(j["bodies"][0]["windows"][i].at(key), value) << key;
  const std::string text = test::read_file(csv);
  EXPECT_EQ(text.rfind("body,index,", 0), 0u) << text.substr(0, 80);
  EXPECT_NE(text.find("\nr1,0,"), std::string::npos);
  const test::CommandResult table = test::run_foresight(
      "detect --tracking " + quoted(path) + " --swarm --body r1 --samples 10 --period 5");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("body         window"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("\nr1           "), std::string::npos) << table.out;
}

std::vector<json> window_records(const std::string& out, const std::string& body) {
  std::vector<json> w;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    const json r = json::parse(line);
    if (r.at("event") == "window" && r.at("body") == body) w.push_back(r);
  }
  return w;
}

TEST(SwarmDetectCli, FollowStreamsTheWindowsOfTheRecordedSwarmBitForBit) {
  const std::string run = test::recorded("swarm/fault_epuck2_at_60s.tracking.csv");
  FORESIGHT_REQUIRE_DATA(run, "the recorded swarm run fault_epuck2_at_60s");
  const std::string flags =
      " --swarm --body epuck1 --body epuck2 --body epuck3 --body epuck4 --body epuck5 "
      "--samples 20 --period 5 --json";
  for (const char* neighbours : {"replayed", "simulated"}) {
    SCOPED_TRACE(neighbours);
    const std::string with = flags + " --neighbours " + neighbours;
    const test::CommandResult batch =
        test::run_foresight("detect --tracking " + quoted(run) + with);
    ASSERT_EQ(batch.exit_code, 0) << batch.err;
    const test::CommandResult live =
        test::run_foresight_fed("FORESIGHT replay --tracking " + quoted(run) + " --rate 100000",
                                "detect --follow --tracking -" + with);
    ASSERT_EQ(live.exit_code, 0) << live.err;
    const json b = json::parse(batch.out);
    ASSERT_EQ(b.at("bodies").size(), 5u);
    int scored = 0;
    for (const json& body : b["bodies"]) {
      const std::vector<json> w = window_records(live.out, body.at("body"));
      const json& windows = body.at("windows");
      ASSERT_EQ(w.size(), windows.size()) << body["body"];
      for (std::size_t i = 0; i < w.size(); ++i) {
        scored += windows[i].at("skipped").get<bool>() ? 0 : 1;
        for (const auto& [key, value] : windows[i].items())
          EXPECT_EQ(w[i].at(key), value) << body["body"] << " window " << i << " " << key;
      }
    }
    EXPECT_GT(scored, 100);  // 5 robots, 23 windows each: nearly all scored
  }
}

}  // namespace swarm_detect_cli_test
}  // namespace
}  // namespace foresight
