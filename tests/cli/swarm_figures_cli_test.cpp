// detect --swarm --figures: the figures and their data are written, the data holds a record per
// body (its track, windows and the clouds of its flagged windows), `foresight figures` redraws
// them, and a damaged data file is refused naming the key.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "foresight/track/floor_track.hpp"
#include "foresight/track/motive_csv.hpp"
#include "support/test_support.hpp"
#include "track/body_stream.hpp"

namespace foresight {
namespace {

using nlohmann::json;
using test::quoted;

/// The sample's faulty long run up to `until_s` as frame lines of two robots: `near`, the
/// tracked e-puck, and `far`, the same run turned by half a turn about the arena's centre (a
/// robot that mirrors it), and of a static marker set `marker` that --body leaves out.
std::string mirrored_pair(double until_s, int& frames) {
  const MotiveTake take =
      read_motive_csv(test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv"));
  std::string s = std::string(kFrameLinesHeader) + "\n";
  frames = 0;
  for (const TrackedSample& sample : find_body(take, "epuck").samples) {
    Pose2 p;
    if (sample.t_s > until_s || !floor_pose(sample, UpAxis::y, p)) continue;
    const double turned = p.theta_rad > 0.0 ? p.theta_rad - M_PI : p.theta_rad + M_PI;
    char b[400];
    std::snprintf(b, sizeof b,
                  "%.17g,near,%.17g,%.17g,%.17g\n%.17g,far,%.17g,%.17g,%.17g\n"
                  "%.17g,marker,0.3,0,0\n",
                  sample.t_s, p.x_m, p.y_m, p.theta_rad, sample.t_s, -p.x_m, -p.y_m, turned,
                  sample.t_s);
    s += b;
    ++frames;
  }
  return s;
}

TEST(SwarmFiguresCli, DrawsEveryRobotsTrackAndPValuesAndTheCloudsOfItsFlaggedWindows) {
  test::ScratchDir dir;
  int frames = 0;
  const std::string run = dir.write("pair.csv", mirrored_pair(40.0, frames));
  ASSERT_GT(frames, 1000);
  const std::string figures = dir.file("figures");
  const test::CommandResult r = test::run_foresight(
      "detect --tracking " + quoted(run) +
      " --swarm --body near --body far --samples 10 --period 10 --score distance --threshold "
      "0.002 --figures " +
      quoted(figures) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json out = json::parse(r.out);
  EXPECT_EQ(out.at("figures").size(), 5u);  // two figures as PNG and SVG, and their data
  for (const char* name : {"detect_swarm_tracks", "detect_swarm_p_values"}) {
    for (const char* ext : {".png", ".svg"}) {
      const std::string f = figures + "/" + name + ext;
      EXPECT_TRUE(std::filesystem::exists(f)) << f;
      EXPECT_GT(std::filesystem::file_size(f), 1000u) << f;
    }
  }
  EXPECT_EQ(test::read_file(figures + "/detect_swarm_tracks.png").substr(1, 3), "PNG");
  EXPECT_NE(test::read_file(figures + "/detect_swarm_p_values.svg").find("<svg"),
            std::string::npos);

  // The data: one record a body, in --body order, with the windows of the run's output, the
  // body's track sampled every 0.1 s, and the endpoints of exactly its flagged windows.
  const json data = json::parse(test::read_file(figures + "/detect_swarm_data.json"));
  EXPECT_EQ(data.at("figure_kind"), "detect_swarm");
  ASSERT_EQ(data.at("bodies").size(), 2u);
  int flagged = 0, clear = 0;
  for (std::size_t k = 0; k < 2; ++k) {
    const json& b = data["bodies"][k];
    SCOPED_TRACE(b.at("body").get<std::string>());
    EXPECT_EQ(b["body"], out["bodies"][k]["body"]);
    EXPECT_EQ(b["body"], k == 0 ? "near" : "far");
    const json& path = b.at("observed_path");
    EXPECT_NEAR(double(path.size()), 40.0 / 0.1 + 1.0, 3.0);
    EXPECT_LE(path.back()[0].get<double>(), 40.0);
    ASSERT_EQ(b.at("windows").size(), out["bodies"][k]["windows"].size());
    ASSERT_EQ(b["windows"].size(), 4u);
    bool any = false;
    for (std::size_t i = 0; i < b["windows"].size(); ++i) {
      const json& w = b["windows"][i];
      EXPECT_EQ(w.at("p_value"), out["bodies"][k]["windows"][i].at("p_value"));
      const bool fault = !w.at("skipped").get<bool>() && w.at("fault").get<bool>();
      EXPECT_EQ(w.contains("endpoints_m"), fault) << i;
      if (fault) EXPECT_EQ(w["endpoints_m"].size(), 10u);
      any = any || fault;
      (fault ? flagged : clear) += 1;
    }
    EXPECT_EQ(b.at("flagged"), any);
  }
  EXPECT_GT(flagged, 0);
  EXPECT_GT(clear, 0);

  // `foresight figures` draws the same figures again from the data alone.
  const std::string again = dir.file("again");
  const test::CommandResult redrawn = test::run_foresight(
      "figures --data " + quoted(figures + "/detect_swarm_data.json") + " --out " + quoted(again));
  ASSERT_EQ(redrawn.exit_code, 0) << redrawn.err;
  EXPECT_TRUE(std::filesystem::exists(again + "/detect_swarm_p_values.png"));

  // A damaged data file is refused naming the key at fault, and nothing is drawn.
  json broken = data;
  broken["bodies"][1]["observed_path"][3] = {1.0, 2.0};
  const std::string bad = dir.write("broken.json", broken.dump());
  const std::string none = dir.file("none");
  test::expect_refused(
      test::run_foresight("figures --data " + quoted(bad) + " --out " + quoted(none)),
      "'bodies[1].observed_path[3]' must hold 3 elements, not 2");
  EXPECT_FALSE(std::filesystem::exists(none));
}

}  // namespace
}  // namespace foresight
