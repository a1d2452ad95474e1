// The plain pose CSV: exact round trip, untracked frames skipped, broken files refused.
#include "foresight/track/pose_csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "foresight/core/error.hpp"
#include "foresight/track/floor_track.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

using test::expect_input_error;
using test::recorded;

TEST(PoseCsv, RoundTripIsExact) {
  const std::vector<TimedPose> poses{{0.0, {0.2030721, -0.2011563, 0.7539}},
                                     {1.0 / 120.0, {-1e-7, 0.4, -M_PI + 1e-9}},
                                     {0.1, {0.0, 0.0, M_PI}}};
  test::ScratchDir dir;
  const std::string text = format_pose_csv(poses);
  EXPECT_EQ(text.rfind("t_s,x_m,y_m,theta_rad\n", 0), 0u);
  const std::vector<TimedPose> back = read_pose_csv(dir.write("p.csv", text));
  ASSERT_EQ(back.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(back[i].t_s, poses[i].t_s);
    EXPECT_EQ(back[i].pose.x_m, poses[i].pose.x_m);
    EXPECT_EQ(back[i].pose.y_m, poses[i].pose.y_m);
    EXPECT_EQ(back[i].pose.theta_rad, poses[i].pose.theta_rad);
  }
}

TEST(PoseCsv, UntrackedFramesAreSkipped) {
  FloorTrack track;
  track.t_s = {0.0, 0.5, 1.0};
  track.pose = {{1, 2, 0.5}, {}, {3, 4, -0.5}};
  track.valid = {true, false, true};
  EXPECT_EQ(format_pose_csv(track), "t_s,x_m,y_m,theta_rad\n0,1,2,0.5\n1,3,4,-0.5\n");
}

TEST(PoseCsv, HeaderOnlyGivesNoPoses) {
  test::ScratchDir dir;
  EXPECT_TRUE(read_pose_csv(dir.write("p.csv", "t_s,x_m,y_m,theta_rad\n")).empty());
}

TEST(PoseCsv, CrlfAndTrailingBlankLinesAreAccepted) {
  test::ScratchDir dir;
  const auto p = read_pose_csv(dir.write("p.csv", "t_s,x_m,y_m,theta_rad\r\n0,1,2,3\r\n\r\n"));
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].pose.theta_rad, 3.0);
}

TEST(PoseCsv, RecordedTrackRoundTrips) {
  const std::string path = recorded("repeats/healthy_00.tracking.csv");
  FORESIGHT_REQUIRE_DATA(path, "the recorded repeats/healthy_00.tracking.csv");
  const MotiveTake take = read_motive_csv(path);
  const FloorTrack track = to_floor_track(find_body(take, "epuck"), UpAxis::y);
  test::ScratchDir dir;
  const std::vector<TimedPose> poses = read_pose_csv(dir.write("e.csv", format_pose_csv(track)));
  ASSERT_EQ(poses.size(), 2394u);  // the 2401 frames less 7 untracked
  std::size_t k = 0;
  for (std::size_t i = 0; i < track.size(); ++i) {
    if (!track.valid[i]) continue;
    ASSERT_EQ(poses[k].t_s, track.t_s[i]);
    ASSERT_EQ(poses[k].pose.x_m, track.pose[i].x_m);
    ASSERT_EQ(poses[k].pose.theta_rad, track.pose[i].theta_rad);
    ++k;
  }
}

class BrokenPoseCsv : public ::testing::Test {
 protected:
  test::ScratchDir dir;
  std::string write(const std::string& text) { return dir.write("bad.csv", text); }
  static constexpr const char* kHead = "t_s,x_m,y_m,theta_rad\n";
};

TEST_F(BrokenPoseCsv, EmptyBinaryOrWrongHeader) {
  test::expect_empty_binary_and_wrong_header_refused(
      dir, "bad.csv", [](const std::string& p) { read_pose_csv(p); },
      std::string("t_s\0\x01\x02", 6), "t,x,y,theta\n0,0,0,0\n",
      "expected 't_s,x_m,y_m,theta_rad'");
}

/// Rows after the header (BrokenInput::input) that are refused.
class BrokenPoseCsvRows : public BrokenPoseCsv,
                          public ::testing::WithParamInterface<test::BrokenInput> {};

TEST_P(BrokenPoseCsvRows, AreRefusedAtTheirLine) {
  const test::BrokenInput& c = GetParam();
  const std::string p = write(std::string(kHead) + c.input);
  expect_input_error([&] { read_pose_csv(p); }, p, c.line, c.fragment);
}

INSTANTIATE_TEST_SUITE_P(
    BrokenPoseCsv, BrokenPoseCsvRows,
    ::testing::Values(
        test::BrokenInput{"ShortRow", "0,0,0,0\n0.1,0,0\n", 3, "row has 3 fields, expected 4"},
        test::BrokenInput{"EmptyField", "0,0,,0\n", 2, "y_m is not a finite number"},
        test::BrokenInput{"NanText", "0,0,0,0\n0.1,NaN,0,0\n", 3, "x_m is not a finite number"},
        test::BrokenInput{"TimeBackwards", "0,0,0,0\n0.2,0,0,0\n0.1,0,0,0\n", 4,
                          "t_s 0.1 does not increase"},
        test::BrokenInput{"TimeRepeats", "0,0,0,0\n0,0,0,0\n", 3, "does not increase"},
        test::BrokenInput{"AbsurdCoordinate", "0,2000,0,0\n", 2, "beyond 1000 m"}),
    test::broken_input_name);

}  // namespace
}  // namespace foresight
