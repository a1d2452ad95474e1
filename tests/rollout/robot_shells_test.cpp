// The other robots' shells as a robot's rays see them (src/rollout/robot_shells.hpp), in every
// fidelity: the cylinder's distance and incidence for level and tilted rays, its height, the
// nearer of the scenery's hit and the shells', the shells' reflectance for each sensor model,
// and the lookup model's reading of a shell.
#include "rollout/robot_shells.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "foresight/core/error.hpp"
#include "sensor/epuck_shell.hpp"

namespace foresight::robot_shells_test {
namespace {

constexpr double kR = kEpuckShellRadiusM;
constexpr double kHeightM = 0.048;
constexpr double kReflectance = 0.6;

/// The hit of one ray on the shells at (x[c], y[c]) (nothing else in its way).
RayHit cast(const std::vector<double>& x, const std::vector<double>& y, const Vec3& from,
            const Vec3& direction, double length_m, bool horizontal = false) {
  const ShellCircles shells{x.data(), y.data(), static_cast<int>(x.size()), kHeightM, kReflectance};
  RayHit hit;
  const std::uint64_t seen = see_shells(shells, from, &direction, 1, length_m, horizontal, &hit);
  EXPECT_EQ(seen, hit.hit ? 1u : 0u);
  return hit;
}

TEST(RobotShells, ALevelRayMeetsTheCylinderWithItsIncidence) {
  for (const bool horizontal : {false, true}) {
    const RayHit h = cast({0.1}, {0.02}, {0.0, 0.0, 0.03}, {1.0, 0.0, 0.0}, 0.2, horizontal);
    ASSERT_TRUE(h.hit);
    const double half_chord = std::sqrt(kR * kR - 0.02 * 0.02);
    EXPECT_NEAR(h.distance_m, 0.1 - half_chord, 1e-15);
    EXPECT_NEAR(h.cos_incidence, half_chord / kR, 1e-15);
    EXPECT_EQ(h.reflectance, kReflectance);
    // Beyond the ray's length, passing beside it, or pointing away: no hit.
    EXPECT_FALSE(cast({0.1}, {0.02}, {0.0, 0.0, 0.03}, {1.0, 0.0, 0.0}, 0.05, horizontal).hit);
    EXPECT_FALSE(cast({0.1}, {0.02}, {0.0, 0.06, 0.03}, {1.0, 0.0, 0.0}, 0.2, horizontal).hit);
    EXPECT_FALSE(cast({0.1}, {0.02}, {0.0, 0.0, 0.03}, {-1.0, 0.0, 0.0}, 0.2, horizontal).hit);
    // Above the shell's top: no hit.
    EXPECT_FALSE(cast({0.1}, {0.02}, {0.0, 0.0, 0.05}, {1.0, 0.0, 0.0}, 0.2, horizontal).hit);
  }
}

TEST(RobotShells, ATiltedRayMeetsItFartherAndMoreObliquely) {
  const double e = 0.1;  // elevation (rad)
  const RayHit h = cast({0.1}, {0.0}, {0.0, 0.0, 0.03}, {std::cos(e), 0.0, std::sin(e)}, 0.2);
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance_m, (0.1 - kR) / std::cos(e), 1e-15);
  EXPECT_NEAR(h.cos_incidence, std::cos(e), 1e-15);
  // Steep enough to pass over the shell's top (0.048 m), or under the floor: no hit.
  const double up = 0.4, down = -0.6;
  EXPECT_GT(0.03 + (0.1 - kR) * std::tan(up), kHeightM);
  EXPECT_FALSE(cast({0.1}, {0.0}, {0.0, 0.0, 0.03}, {std::cos(up), 0.0, std::sin(up)}, 0.2).hit);
  EXPECT_LT(0.03 + (0.1 - kR) * std::tan(down), 0.0);
  EXPECT_FALSE(
      cast({0.1}, {0.0}, {0.0, 0.0, 0.03}, {std::cos(down), 0.0, std::sin(down)}, 0.2).hit);
  // A vertical ray runs along the shells.
  EXPECT_FALSE(cast({0.1}, {0.0}, {0.1 - kR - 1e-3, 0.0, 0.03}, {0.0, 0.0, 1.0}, 0.2).hit);
}

TEST(RobotShells, TheNearestOfTheSceneryAndTheShellsWins) {
  const std::vector<double> x{0.2, 0.1}, y{0.0, 0.0};  // the nearer shell second
  const ShellCircles shells{x.data(), y.data(), 2, kHeightM, kReflectance};
  for (const double scenery_m : {0.03, 0.09}) {
    const Vec3 from{0.0, 0.0, 0.03};
    const Vec3 directions[3] = {{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.99, 0.141, 0.0}};
    RayHit fan[3];
    for (RayHit& h : fan) h = {true, scenery_m, 0.5, 1.0};
    const std::uint64_t seen = see_shells(shells, from, directions, 3, 0.3, false, fan);
    const double shell_m = 0.1 - kR;
    EXPECT_EQ(fan[0].distance_m, std::min(scenery_m, shell_m));
    EXPECT_EQ(fan[0].reflectance, scenery_m < shell_m ? 1.0 : kReflectance);
    EXPECT_EQ(fan[1].distance_m, scenery_m);  // beside the shells: the scenery's
    EXPECT_EQ(seen & 1u, scenery_m < shell_m ? 0u : 1u);
    EXPECT_EQ(seen & 2u, 0u);
  }
}

Calibration with_reflectances() {
  Calibration c;
  c.source = "cal.yaml";
  c.has_ir_ray = true;
  c.ir_lookup.surface = "arena_wall";
  c.ir_ray.reflectance = {{"arena_wall", 0.8}, {kEpuckShellSurface, 0.6}};
  return c;
}

TEST(RobotShells, TheirReflectanceIsTheSensorModels) {
  Calibration c = with_reflectances();
  EXPECT_EQ(shell_reflectance(c, SensorModel::ray), 0.6);
  EXPECT_EQ(shell_reflectance(c, SensorModel::lookup), 0.6 / 0.8);
  // The lookup model needs the table's surface as well; both need the shell's.
  c.ir_ray.reflectance.erase("arena_wall");
  EXPECT_EQ(shell_reflectance(c, SensorModel::ray), 0.6);
  EXPECT_THROW(shell_reflectance(c, SensorModel::lookup), InputError);
  c = with_reflectances();
  c.ir_ray.reflectance.erase(kEpuckShellSurface);
  try {
    shell_reflectance(c, SensorModel::ray);
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("cal.yaml: surface 'epuck_shell'", 0), 0u) << e.what();
  }
}

TEST(RobotShells, TheLookupModelScalesTheReflectedPart) {
  double mean = 900.0, half_width = 30.0;
  shell_lookup_reading(0.5, 100.0, 10.0, mean, half_width);
  EXPECT_EQ(mean, 500.0);
  EXPECT_EQ(half_width, 20.0);
}

}  // namespace
}  // namespace foresight::robot_shells_test
