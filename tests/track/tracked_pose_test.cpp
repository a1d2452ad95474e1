// Tracked pose to robot pose: the pivot offset, interpolation across dropped frames (headings
// across the +-pi seam), gaps reported with their reason, and reading runs from both formats.
#include "foresight/track/tracked_pose.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "foresight/core/error.hpp"
#include "foresight/track/floor_track.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

RobotTrack track_of(const std::vector<double>& t, const std::vector<Pose2>& p) {
  RobotTrack r;
  r.source = "synthetic";
  r.t_s = t;
  r.pose = p;
  return r;
}

TEST(TrackedPose, MovesThePivotToTheRobotCentre) {
  TrackingCalibration pivot;
  pivot.pivot_x_m = 0.01;
  pivot.pivot_y_m = 0.002;
  // Heading 90 deg: the robot's +x is the world's +y, its +y the world's -x.
  const Pose2 c = robot_pose_from_pivot({0.5, 0.25, M_PI / 2}, pivot);
  EXPECT_NEAR(c.x_m, 0.5 + 0.002, 1e-15);
  EXPECT_NEAR(c.y_m, 0.25 - 0.01, 1e-15);
  EXPECT_DOUBLE_EQ(c.theta_rad, M_PI / 2);
  // No offset: unchanged.
  const Pose2 same = robot_pose_from_pivot({0.1, -0.2, 1.0}, TrackingCalibration{});
  EXPECT_DOUBLE_EQ(same.x_m, 0.1);
  EXPECT_DOUBLE_EQ(same.y_m, -0.2);
}

TEST(TrackedPose, AppliesThePivotToEveryValidFrameOnly) {
  FloorTrack floor;
  floor.t_s = {0.0, 0.1, 0.2};
  floor.pose = {{0, 0, 0}, {9, 9, 9}, {1, 0, M_PI}};
  floor.valid = {true, false, true};
  TrackingCalibration pivot;
  pivot.pivot_x_m = 0.01;
  const RobotTrack r = robot_track(floor, pivot, "f");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_DOUBLE_EQ(r.t_s[1], 0.2);
  EXPECT_NEAR(r.pose[0].x_m, -0.01, 1e-15);
  EXPECT_NEAR(r.pose[1].x_m, 1.01, 1e-15);  // heading pi: the pivot lies on the world -x side
}

TEST(TrackedPose, InterpolatesAcrossADroppedFrame) {
  const RobotTrack r = track_of({0.0, 0.1, 0.3}, {{0, 0, 0}, {0.1, 0.2, 0.2}, {0.3, 0.2, 0.4}});
  const PoseAtTime at = pose_at(r, 0.25, 0.25);
  ASSERT_TRUE(at.available) << at.reason;
  EXPECT_NEAR(at.pose.x_m, 0.25, 1e-12);
  EXPECT_NEAR(at.pose.y_m, 0.2, 1e-12);
  EXPECT_NEAR(at.pose.theta_rad, 0.35, 1e-12);
  const PoseAtTime exact = pose_at(r, 0.1 + 4e-7, 0.0);  // within the microsecond tolerance
  ASSERT_TRUE(exact.available);
  EXPECT_DOUBLE_EQ(exact.pose.x_m, 0.1);
}

TEST(TrackedPose, InterpolatesHeadingsAlongTheShorterArc) {
  const double a = M_PI - 0.1, b = -M_PI + 0.1;  // 0.2 rad apart across the seam
  const RobotTrack r = track_of({0.0, 0.1}, {{0, 0, a}, {0, 0, b}});
  const PoseAtTime mid = pose_at(r, 0.05, 1.0);
  ASSERT_TRUE(mid.available);
  EXPECT_NEAR(std::abs(mid.pose.theta_rad), M_PI, 1e-12);  // not 0, the long way round
  const PoseAtTime quarter = pose_at(r, 0.025, 1.0);
  EXPECT_NEAR(quarter.pose.theta_rad, M_PI - 0.05, 1e-12);
  const PoseAtTime late = pose_at(r, 0.075, 1.0);
  EXPECT_NEAR(late.pose.theta_rad, -M_PI + 0.05, 1e-12);
}

TEST(TrackedPose, ReportsWhyAPoseIsMissing) {
  const RobotTrack r = track_of({1.0, 1.1, 2.0}, {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}});
  const PoseAtTime gap = pose_at(r, 1.5, 0.2);
  EXPECT_FALSE(gap.available);
  EXPECT_NE(gap.reason.find("not tracked from 1.1 s to 2 s"), std::string::npos) << gap.reason;
  EXPECT_TRUE(pose_at(r, 1.5, 0.9).available);  // the same gap, bridged by a longer tolerance
  const PoseAtTime before = pose_at(r, 0.5, 0.2);
  EXPECT_FALSE(before.available);
  EXPECT_NE(before.reason.find("before the first"), std::string::npos);
  const PoseAtTime after = pose_at(r, 2.5, 0.2);
  EXPECT_FALSE(after.available);
  EXPECT_NE(after.reason.find("after the last"), std::string::npos);
}

TEST(TrackedPose, ReadsTheSampleMotiveExportAndItsPoseCsv) {
  const std::string motive = test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv");
  const RobotTrack r = load_robot_track(motive, "epuck", UpAxis::y, TrackingCalibration{});
  EXPECT_EQ(r.size(), 14351u);  // 14401 frames, 50 of them dropped
  EXPECT_DOUBLE_EQ(r.t_s.front(), 0.0);
  EXPECT_DOUBLE_EQ(r.t_s.back(), 120.0);
  // The README: start about (0, 0) mm heading 30 deg.
  EXPECT_NEAR(r.pose.front().x_m, 0.0, 0.02);
  EXPECT_NEAR(r.pose.front().y_m, 0.0, 0.02);
  EXPECT_NEAR(r.pose.front().theta_rad, M_PI / 6, 0.05);

  test::ScratchDir dir;
  const std::string csv =
      dir.write("run.csv", "t_s,x_m,y_m,theta_rad\n0,0.1,0.2,3\n0.5,0.2,0.2,7\n");
  const RobotTrack p = load_robot_track(csv, "ignored", UpAxis::y, TrackingCalibration{});
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(p.pose[1].theta_rad, 7 - 2 * M_PI, 1e-12);  // headings wrapped
}

TEST(TrackedPose, RefusesBadRuns) {
  const std::string motive = test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv");
  try {
    load_robot_track(motive, "robot", UpAxis::y, TrackingCalibration{});
    FAIL() << "a body that is not in the file was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("arena, epuck"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_robot_track(motive, "", UpAxis::y, TrackingCalibration{}), InputError);
  test::ScratchDir dir;
  const std::string cut = dir.write("cut.csv", "t_s,x_m,y_m,theta_rad\n0,0,0,0\n0.1,0.1,0");
  try {
    load_robot_track(cut, "", UpAxis::y, TrackingCalibration{});
    FAIL() << "a truncated pose CSV was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(cut + ":3:"), std::string::npos) << e.what();
  }
  const std::string one = dir.write("one.csv", "t_s,x_m,y_m,theta_rad\n0,0,0,0\n");
  EXPECT_THROW(load_robot_track(one, "", UpAxis::y, TrackingCalibration{}), InputError);
}

}  // namespace
}  // namespace foresight
