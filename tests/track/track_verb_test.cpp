// `foresight track`: listing bodies (JSON and table), converting one to a pose CSV, and bad
// input giving exit 2, one line on stderr and no output file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "foresight/track/pose_csv.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

using test::expect_refused;
using test::quoted;
using test::recorded;

/// The command's tests, each with a scratch directory `dir`; most read the recorded sample.
class TrackVerb : public testing::Test {
 protected:
  /// `foresight track --tracking <the sample>` followed by `args`.
  test::CommandResult track_sample(const std::string& args) const {
    return test::run_foresight("track --tracking " + quoted(sample) + args);
  }

  const std::string sample = recorded(kSample);
  test::ScratchDir dir;
  static constexpr const char* kSample = "repeats/healthy_00.tracking.csv";
};

TEST_F(TrackVerb, ListsTheThirdPartyBodiesAsJson) {
  const std::string path = test::shared_path("data/thirdparty/motive_pathviewr_example.csv");
  FORESIGHT_REQUIRE_DATA(path, "../shared/data/thirdparty/motive_pathviewr_example.csv");
  const auto r = test::run_foresight("track --tracking " + quoted(path) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["bodies"].size(), 3u);
  const std::vector<std::string> names{"device02", "device03", "device05"};
  const std::vector<int> valid{933, 932, 748};
  for (std::size_t b = 0; b < 3; ++b) {
    const nlohmann::json& body = j["bodies"][b];
    EXPECT_EQ(body["name"], names[b]);
    EXPECT_EQ(body["frames"], 934);
    EXPECT_EQ(body["valid_frames"], valid[b]);
    EXPECT_DOUBLE_EQ(body["t_start_s"].get<double>(), 722.1);
    EXPECT_DOUBLE_EQ(body["t_end_s"].get<double>(), 1051.0);
  }
}

TEST_F(TrackVerb, PrintsATableWithoutJson) {
  FORESIGHT_REQUIRE_DATA(sample, std::string("the recorded ") + kSample);
  const auto r = track_sample("");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("arena"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("epuck"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2394"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("120 Hz"), std::string::npos) << r.out;
}

TEST_F(TrackVerb, WritesTheFloorPosesOfABody) {
  FORESIGHT_REQUIRE_DATA(sample, std::string("the recorded ") + kSample);
  const std::string out = dir.file("epuck.csv");
  const auto r = track_sample(" --body epuck --out " + quoted(out) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["rows"], 2394);
  EXPECT_EQ(j["bodies"][1]["name"], "epuck");
  EXPECT_EQ(j["bodies"][1]["frames"], 2401);
  EXPECT_EQ(j["bodies"][1]["valid_frames"], 2394);
  EXPECT_DOUBLE_EQ(j["bodies"][1]["t_start_s"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["bodies"][1]["t_end_s"].get<double>(), 20.0);
  const std::vector<TimedPose> poses = read_pose_csv(out);
  ASSERT_EQ(poses.size(), 2394u);
  EXPECT_NEAR(poses[0].pose.x_m, 0.203, 0.002);
  EXPECT_NEAR(poses[0].pose.y_m, -0.201, 0.002);
  EXPECT_NEAR(poses[0].pose.theta_rad * 180 / M_PI, 43.2, 0.1);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);  // no temp
}

TEST_F(TrackVerb, UpZUsesYAsTheFloorY) {
  FORESIGHT_REQUIRE_DATA(sample, std::string("the recorded ") + kSample);
  const std::string out = dir.file("z.csv");
  const auto r = track_sample(" --body epuck --up z --out " + quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<TimedPose> poses = read_pose_csv(out);
  ASSERT_FALSE(poses.empty());
  EXPECT_NEAR(poses[0].pose.x_m, 0.203, 0.002);
  EXPECT_NEAR(poses[0].pose.y_m, 0.0452, 0.001);  // Motive Y: the marker height
}

TEST_F(TrackVerb, UnknownBodyIsRefusedAndWritesNothing) {
  FORESIGHT_REQUIRE_DATA(sample, std::string("the recorded ") + kSample);
  const std::string out = dir.file("robot.csv");
  const auto r = track_sample(" --body robot --out " + quoted(out) + " --json");
  expect_refused(r, sample + ":4: no rigid body named 'robot' (bodies: arena, epuck)");
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST_F(TrackVerb, BrokenFileIsRefusedAndLeavesAnOldOutputAlone) {
  FORESIGHT_REQUIRE_DATA(sample, std::string("the recorded ") + kSample);
  const std::string text = test::read_file(sample);
  const std::string cut = dir.write("cut.tracking.csv", text.substr(0, text.size() / 2));
  const std::string out = dir.write("epuck.csv", "old\n");
  const auto r =
      test::run_foresight("track --tracking " + quoted(cut) + " --body epuck --out " + quoted(out));
  expect_refused(r, cut + ":");
  EXPECT_EQ(test::read_file(out), "old\n");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 2);
}

TEST_F(TrackVerb, MissingFileIsRefused) {
  const std::string absent = dir.file("absent.csv");
  expect_refused(test::run_foresight("track --tracking " + quoted(absent)), absent);
}

TEST_F(TrackVerb, UnwritableOutputIsRefusedBeforeReading) {
  const std::string out = dir.file("no/such/dir/out.csv");
  // The input does not exist either: the output is checked first, so the message names it.
  expect_refused(test::run_foresight("track --tracking " + quoted(dir.file("absent.csv")) +
                                     " --body epuck --out " + quoted(out)),
                 out);
}

TEST_F(TrackVerb, OutWithoutBodyIsRefused) {
  const std::string out = dir.file("out.csv");
  expect_refused(test::run_foresight("track --tracking x.csv --out " + quoted(out)), "--body");
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST_F(TrackVerb, BadUpAxisIsRefused) {
  expect_refused(test::run_foresight("track --tracking x.csv --up x"), "--up");
}

TEST_F(TrackVerb, TrackingIsRequired) {
  expect_refused(test::run_foresight("track --json"), "--tracking");
}

}  // namespace
}  // namespace foresight
