// The other robots' shells as a robot's rays see them (src/rollout/robot_shells.hpp): the
// cylinder's distance and incidence for level and tilted rays, its height, the reader's own
// shell left out, and the nearer of the scenery's hit and the shells'.
#include "rollout/robot_shells.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sensor/epuck_shell.hpp"

namespace foresight::robot_shells_test {
namespace {

/// Scenery that every ray meets at `distance_m` (or never, when it is infinite), reflectance 1.
class FixedScenery final : public RayCaster {
 public:
  explicit FixedScenery(double distance_m) : distance_m_(distance_m) {}
  RayHit cast(const Vec3&, const Vec3&, double length_m, bool) const override {
    RayHit h;
    if (distance_m_ <= length_m) {
      h.hit = true;
      h.distance_m = distance_m_;
      h.cos_incidence = 0.5;
    }
    return h;
  }
  void cast_fan(const Vec3& from, const Vec3* d, int count, double length_m,
                RayHit* hits) const override {
    for (int j = 0; j < count; ++j) hits[j] = cast(from, d[j], length_m, false);
  }

 private:
  double distance_m_;
};

constexpr double kR = kEpuckShellRadiusM;
constexpr double kHeightM = 0.048;
constexpr double kReflectance = 0.6;

TEST(RobotShells, ALevelRayMeetsTheCylinderWithItsIncidence) {
  const FixedScenery nothing(INFINITY);
  RobotShells shells(nothing, 2, kHeightM, kReflectance);
  shells.move(0, 0.0, 0.0);
  shells.move(1, 0.1, 0.02);
  shells.set_reader(0);
  const RayHit h = shells.cast({0.0, 0.0, 0.03}, {1.0, 0.0, 0.0}, 0.2);
  ASSERT_TRUE(h.hit);
  const double half_chord = std::sqrt(kR * kR - 0.02 * 0.02);
  EXPECT_NEAR(h.distance_m, 0.1 - half_chord, 1e-15);
  EXPECT_NEAR(h.cos_incidence, half_chord / kR, 1e-15);
  EXPECT_EQ(h.reflectance, kReflectance);
  // Beyond the ray's length, passing beside it, or pointing away: no hit.
  EXPECT_FALSE(shells.cast({0.0, 0.0, 0.03}, {1.0, 0.0, 0.0}, 0.05).hit);
  EXPECT_FALSE(shells.cast({0.0, 0.06, 0.03}, {1.0, 0.0, 0.0}, 0.2).hit);
  EXPECT_FALSE(shells.cast({0.0, 0.0, 0.03}, {-1.0, 0.0, 0.0}, 0.2).hit);
}

TEST(RobotShells, ATiltedRayMeetsItFartherAndMoreObliquely) {
  const FixedScenery nothing(INFINITY);
  RobotShells shells(nothing, 2, kHeightM, kReflectance);
  shells.move(1, 0.1, 0.0);
  shells.set_reader(0);
  const double e = 0.1;  // elevation (rad)
  const RayHit h = shells.cast({0.0, 0.0, 0.03}, {std::cos(e), 0.0, std::sin(e)}, 0.2);
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance_m, (0.1 - kR) / std::cos(e), 1e-15);
  EXPECT_NEAR(h.cos_incidence, std::cos(e), 1e-15);
  // Steep enough to pass over the shell's top (0.048 m), or under the floor: no hit.
  const double up = 0.4, down = -0.6;
  EXPECT_GT(0.03 + (0.1 - kR) * std::tan(up), kHeightM);
  EXPECT_FALSE(shells.cast({0.0, 0.0, 0.03}, {std::cos(up), 0.0, std::sin(up)}, 0.2).hit);
  EXPECT_LT(0.03 + (0.1 - kR) * std::tan(down), 0.0);
  EXPECT_FALSE(shells.cast({0.0, 0.0, 0.03}, {std::cos(down), 0.0, std::sin(down)}, 0.2).hit);
  // A vertical ray runs along the shells.
  EXPECT_FALSE(shells.cast({0.1 - kR - 1e-3, 0.0, 0.03}, {0.0, 0.0, 1.0}, 0.2).hit);
}

TEST(RobotShells, TheReadersOwnShellIsNotSeen) {
  const FixedScenery nothing(INFINITY);
  RobotShells shells(nothing, 3, kHeightM, kReflectance);
  shells.move(0, 0.0, 0.0);
  shells.move(1, 0.1, 0.0);
  shells.move(2, 0.2, 0.0);
  shells.set_reader(1);  // a ray from outside robot 1, through it, meets robot 2
  const RayHit h = shells.cast({0.05, 0.0, 0.03}, {1.0, 0.0, 0.0}, 0.3);
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance_m, 0.15 - kR, 1e-15);
  shells.set_reader(0);
  EXPECT_NEAR(shells.cast({0.05, 0.0, 0.03}, {1.0, 0.0, 0.0}, 0.3).distance_m, 0.05 - kR, 1e-15);
}

TEST(RobotShells, TheNearerOfTheSceneryAndTheShellsWins) {
  for (const double scenery_m : {0.03, 0.09}) {
    const FixedScenery scenery(scenery_m);
    RobotShells shells(scenery, 2, kHeightM, kReflectance);
    shells.move(1, 0.1, 0.0);
    shells.set_reader(0);
    const Vec3 from{0.0, 0.0, 0.03};
    const Vec3 directions[3] = {{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.99, 0.141, 0.0}};
    RayHit fan[3];
    shells.cast_fan(from, directions, 3, 0.2, fan);
    for (int j = 0; j < 3; ++j) {
      const RayHit one = shells.cast(from, directions[j], 0.2);
      EXPECT_EQ(fan[j].distance_m, one.distance_m) << j;
      EXPECT_EQ(fan[j].reflectance, one.reflectance) << j;
    }
    const double shell_m = 0.1 - kR;
    EXPECT_EQ(fan[0].distance_m, std::min(scenery_m, shell_m));
    EXPECT_EQ(fan[0].reflectance, scenery_m < shell_m ? 1.0 : kReflectance);
    EXPECT_EQ(fan[1].distance_m, scenery_m);  // beside the shell: the scenery's
  }
  // walls_only (check_start's question) sees no shell.
  const FixedScenery nothing(INFINITY);
  RobotShells shells(nothing, 2, kHeightM, kReflectance);
  shells.move(1, 0.1, 0.0);
  EXPECT_FALSE(shells.cast({0.0, 0.0, 0.03}, {1.0, 0.0, 0.0}, 0.2, true).hit);
}

}  // namespace
}  // namespace foresight::robot_shells_test
