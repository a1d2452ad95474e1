// `calibrate motion` refuses a tracking paired with a log that does not drive it (another run's,
// mirrored, late, or the wrong rigid body), which it fitted with exit 0 before.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_support.hpp"

namespace foresight {
namespace {

std::string sample_repeat_file(const std::string& name) {
  return test::repo_path("data/sample/repeats/" + name);
}

/// `calibrate motion` of one tracking and one log into DIR/m.yaml, which must be refused.
void expect_motion_refused(const test::ScratchDir& dir, const std::string& tracking,
                           const std::string& onboard, const std::string& extra,
                           const std::string& fragment) {
  const test::CommandResult r =
      test::run_foresight("calibrate motion --tracking " + test::quoted(tracking) + " --onboard " +
                          test::quoted(onboard) + extra + " --out " + dir.file("m.yaml"));
  test::expect_refused(r, fragment);
  EXPECT_FALSE(std::filesystem::exists(dir.file("m.yaml")));
}

TEST(MotionPairing, RefusesATrackingWithAnotherRunsLog) {
  // Was fitted with exit 0: heading residual 0.059 rad against 0.0032 for the right log.
  test::ScratchDir dir;
  expect_motion_refused(dir, sample_repeat_file("healthy_00.tracking.csv"),
                        sample_repeat_file("healthy_01.onboard.csv"), "",
                        "healthy_01.onboard.csv: does not drive");
}

TEST(MotionPairing, RefusesALogWithItsWheelsSwapped) {
  test::ScratchDir dir;
  const std::string mirrored =
      dir.write("mirrored.onboard.csv",
                test::edited_csv(sample_repeat_file("healthy_00.onboard.csv"),
                                 [](std::vector<std::string>& f) { std::swap(f[9], f[10]); }));
  // The fit pushes the separation to 5 times nominal to turn the wrong way as little as it can.
  expect_motion_refused(dir, sample_repeat_file("healthy_00.tracking.csv"), mirrored, "",
                        "healthy_00.tracking.csv: the motion fit ran into the end of the range of "
                        "the wheel separation");
}

TEST(MotionPairing, RefusesALogHalfASecondLate) {
  // Within check_matching_logs's 1 s of the tracking's start, so only the fit can tell.
  test::ScratchDir dir;
  const std::string late =
      dir.write("late.onboard.csv", test::edited_csv(sample_repeat_file("healthy_00.onboard.csv"),
                                                     [](std::vector<std::string>& f) {
                                                       char t[32];
                                                       std::snprintf(t, sizeof t, "%.3f",
                                                                     std::stod(f[0]) + 0.5);
                                                       f[0] = t;
                                                     }));
  expect_motion_refused(dir, sample_repeat_file("healthy_00.tracking.csv"), late, "",
                        "late.onboard.csv: does not drive");
}

TEST(MotionPairing, RefusesTheWrongRigidBody) {
  // The static `arena` body: was fitted with wheels of 4.1 mm, 264 mm apart, exit 0.
  test::ScratchDir dir;
  expect_motion_refused(dir, sample_repeat_file("healthy_00.tracking.csv"),
                        sample_repeat_file("healthy_00.onboard.csv"), " --body arena",
                        "ran into the end of the range of the left wheel radius");
}

}  // namespace
}  // namespace foresight
