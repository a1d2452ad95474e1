// The data of the swarm detection figures (study/swarm_figure_data.hpp) for a swarm of three
// robots: a record per body with its track, its windows and the clouds of exactly its flagged
// windows; accepted by `foresight figures`, which draws both figures from it.
#include "study/swarm_figure_data.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "study/figure_data.hpp"
#include "study/result_json.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

using nlohmann::json;
using test::quoted;

/// Robot k of three: four 10 s windows with five endpoints each, robot k flagged in window k
/// (robot 0 in its first, robot 1 in its second), robot 2's third window skipped (lost) and
/// none of its windows flagged.
DetectionRun robot_run(int k) {
  DetectionRun run;
  run.source = "swarm.csv";
  for (int i = 0; i < 4; ++i) {
    DetectionWindow w;
    w.index = i;
    w.t0_s = 10.0 * i;
    w.t1_s = w.t0_s + 10.0;
    w.start = {0.1 * k, 0.01 * i, 0.0};
    w.observed = {0.1 * k + 0.02, 0.01 * i, 0.0};
    w.predicted_mean_m = {0.1 * k + 0.01, 0.01 * i};
    w.predicted_median_m = w.predicted_mean_m;
    w.predicted_cov_m2 = {{{1e-4, 0.0}, {0.0, 2e-4}}};
    for (int e = 0; e < 5; ++e) w.endpoints.push_back({0.1 * k + 0.002 * e, 0.01 * i, 0.0});
    w.fault = i == k;
    w.p_value = w.fault ? 1e-5 : 0.4;
    w.surprise = w.fault ? 5.0 : 0.4;
    w.distance_m = w.fault ? 0.05 : 0.01;
    w.smoothed_m = w.distance_m;
    if (k == 2 && i == 2) {
      w.skipped = true;
      w.skip_reason = "lost: no pose at t1";
      w.fault = false;
      w.endpoints.clear();
    }
    run.windows.push_back(w);
  }
  if (k < 2) run.first_alarm_s = 10.0 * (k + 1);
  return run;
}

SwarmDetectionRun swarm_run() {
  SwarmDetectionRun run;
  run.source = "swarm.csv";
  run.horizon_s = 10.0;
  run.bodies = {"epuck1", "epuck2", "epuck3"};
  for (int k = 0; k < 3; ++k) run.robots.push_back(robot_run(k));
  return run;
}

/// Robot k's observed path: 41 points over 40 s.
json path_of(int k) {
  ObservedPath path;
  for (int i = 0; i <= 400; ++i) path.add(0.1 * i, {0.1 * k, 0.001 * i, 0.0});
  return path.take();
}

json figure_data(const SwarmDetectionRun& run) {
  json data = {{"tracking", run.source}, {"fidelity", "minimal"}};
  add_swarm_run_json(data, run, false, 25.0);
  add_swarm_figure_data(
      data, run, {path_of(0), path_of(1), path_of(2)},
      figure_context(0.4, decision_region(DetectionScore::surprise, 3.0, 0.07, 3.0)));
  return data;
}

TEST(SwarmFigureData, HoldsARecordPerBodyWithTheCloudsOfItsFlaggedWindowsOnly) {
  const SwarmDetectionRun run = swarm_run();
  const json data = figure_data(run);
  ASSERT_EQ(data.at("bodies").size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const json& b = data["bodies"][k];
    SCOPED_TRACE(run.bodies[k]);
    EXPECT_EQ(b.at("body"), run.bodies[k]);
    EXPECT_EQ(b.at("observed_path").size(), 401u);
    EXPECT_EQ(b.at("flagged"), k < 2);
    ASSERT_EQ(b.at("windows").size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) {
      const json& w = b["windows"][i];
      EXPECT_EQ(w.at("t1_s"), 10.0 * double(i + 1));
      EXPECT_EQ(w.contains("endpoints_m"), i == k && k < 2) << i;
    }
    if (k < 2) EXPECT_EQ(b["windows"][k].at("endpoints_m").size(), 5u);
  }
  EXPECT_EQ(data["bodies"][2]["windows"][2].at("skipped"), true);
  EXPECT_EQ(data.at("onset_s"), 25.0);
  EXPECT_EQ(data.at("figure").at("arena_radius_m"), 0.4);

  // Bodies, runs and paths of different counts are a caller's error.
  json other = {{"tracking", run.source}};
  add_swarm_run_json(other, run, false, std::nullopt);
  EXPECT_THROW(add_swarm_figure_data(other, run, {path_of(0)}, json::object()),
               std::invalid_argument);
}

TEST(SwarmFigureData, IsCheckedAndDrawnByTheFiguresVerb) {
  test::ScratchDir dir;
  json data = figure_data(swarm_run());
  data["figure_kind"] = "detect_swarm";
  const std::string file = dir.write("detect_swarm_data.json", data.dump());
  EXPECT_EQ(read_figure_data(file).at("bodies").size(), 3u);
  const std::string out = dir.file("out");
  const test::CommandResult r =
      test::run_foresight("figures --data " + quoted(file) + " --out " + quoted(out) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"detect_swarm_tracks", "detect_swarm_p_values"})
    for (const char* ext : {".png", ".svg"})
      EXPECT_TRUE(std::filesystem::exists(out + "/" + name + ext)) << name << ext;
  // A flagged window's cloud without its mean is refused, naming it.
  data["bodies"][1]["windows"][1].erase("predicted_mean_m");
  const std::string bad = dir.write("bad.json", data.dump());
  const std::string message = test::error_of([&] { read_figure_data(bad); });
  EXPECT_NE(message.find("'bodies[1].windows[1].predicted_mean_m' is missing"), std::string::npos)
      << message;
}

}  // namespace
}  // namespace foresight
