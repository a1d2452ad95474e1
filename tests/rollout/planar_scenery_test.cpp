// The planar scenery (src/rollout/planar_scenery.hpp) against Bullet's ray casts into the
// meshes (src/sim/bullet/scenery.hpp, itself checked against a brute-force search), for
// horizontal rays from the sensors' height, with and without obstacles, from anywhere inside
// the wall.
#include "rollout/planar_scenery.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/rng.hpp"
#include "rollout/ir_sensors.hpp"
#include "sim/bullet/bullet_test_support.hpp"
#include "sim/bullet/scenery.hpp"

namespace foresight {
namespace {

/// How far the wall's mesh lies from its circle (the vertices' and the sides' middles').
double wall_mesh_deviation_m(const Arena& arena) {
  double deviation = 0.0;
  for (const WallPanel& p : arena.panels) {
    for (const auto& t : p.mesh.triangles) {
      for (int k = 0; k < 3; ++k) {
        const auto& a = p.mesh.vertices_m[t[k]];
        const auto& b = p.mesh.vertices_m[t[(k + 1) % 3]];
        const double ra = std::hypot(a[0], a[1]),
                     rm = std::hypot(0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]));
        if (ra < arena.radius_m + 1e-3) deviation = std::max(deviation, ra - arena.radius_m);
        if (rm < arena.radius_m + 1e-3)
          deviation = std::max(deviation, std::abs(rm - arena.radius_m));
      }
    }
  }
  return deviation;
}

/// Horizontal rays from the sensors' height anywhere inside the wall: the planar scenery meets
/// the wall circle (at radius R, on the panel Arena::surface_at names) where Bullet meets the
/// mesh to within the mesh's distance from the circle (and incidence to within the sides'
/// turn), and obstacles exactly where Bullet does.
void expect_same_hits(const Scene& scene, int rays) {
  const Arena& arena = scene.arena;
  const double z = scene.robot.ir[0].z_m;
  const PlanarScenery planar(arena, &scene.calibration.ir_ray, "test", {z, z});
  const Scenery bullet(arena, &scene.calibration.ir_ray, "test",
                       ray_origins(scene.robot, Dynamics::kinematic));
  const auto& rho = scene.calibration.ir_ray.reflectance;
  const double deviation = wall_mesh_deviation_m(arena);
  ASSERT_GT(deviation, 0.0);
  ASSERT_LT(deviation, 1e-4);  // require_circular_wall's bound
  Rng rng(5, 0);
  int wall_hits = 0, obstacle_hits = 0, near_edges = 0;
  for (int k = 0; k < rays; ++k) {
    const double r = bullet.wall_clearance_m() * std::sqrt(rng.uniform01());
    const double a = 2 * M_PI * rng.uniform01(), heading = 2 * M_PI * rng.uniform01();
    const Vec3 from{r * std::cos(a), r * std::sin(a), z};
    const Vec3 u{std::cos(heading), std::sin(heading), 0.0};
    const double length = k % 3 == 0 ? 0.5 : 0.12;
    const RayHit want = bullet.cast(from, u, length), got = planar.cast(from, u, length);
    const RayHit wall = planar.cast(from, u, length, true);
    const RayHit bullet_wall = bullet.cast(from, u, length, true);
    if (wall.hit) {
      const double hx = from[0] + wall.distance_m * u[0], hy = from[1] + wall.distance_m * u[1];
      EXPECT_NEAR(std::hypot(hx, hy), arena.radius_m, 1e-12) << "ray " << k;
      EXPECT_NEAR(wall.cos_incidence, std::abs(hx * u[0] + hy * u[1]) / arena.radius_m, 1e-12);
      EXPECT_EQ(wall.reflectance, rho.at(arena.surface_at(std::atan2(hy, hx)))) << "ray " << k;
    }
    // The wall, within the mesh's deviation: rays ending that near it may see it in one and
    // not the other, and so may rays across a panel border.
    const bool wall_edge =
        wall.hit != bullet_wall.hit || wall.reflectance != bullet_wall.reflectance;
    if (wall_edge) {
      ++near_edges;
      continue;
    }
    if (wall.hit) {
      ++wall_hits;
      // Distance along the ray: the deviation over the cosine of incidence.
      EXPECT_NEAR(wall.distance_m, bullet_wall.distance_m,
                  2.0 * deviation / std::max(wall.cos_incidence, 0.05))
          << "ray " << k;
      EXPECT_NEAR(wall.cos_incidence, bullet_wall.cos_incidence, 0.01) << "ray " << k;
    }
    // Obstacles: the same, to rounding, where they are nearer than the wall.
    if (want.hit && (!bullet_wall.hit || want.distance_m < bullet_wall.distance_m - 1e-4)) {
      ++obstacle_hits;
      ASSERT_TRUE(got.hit) << "ray " << k;
      EXPECT_NEAR(got.distance_m, want.distance_m, 1e-9) << "ray " << k;
      EXPECT_NEAR(got.cos_incidence, want.cos_incidence, 1e-9) << "ray " << k;
      EXPECT_EQ(got.reflectance, want.reflectance) << "ray " << k;
    }
  }
  EXPECT_LT(near_edges, rays / 200) << near_edges << " of " << rays << " rays";
  EXPECT_GT(wall_hits, rays / 3);
  if (!arena.obstacles.empty()) EXPECT_GT(obstacle_hits, rays / 100);
}

TEST(PlanarScenery, FindsWhatBulletFindsInTheShippedArena) {
  expect_same_hits(test::scene_with_ray_model("raycast"), 20000);
}

TEST(PlanarScenery, FindsWhatBulletFindsAmongObstacles) {
  Scene scene = test::scene_with_test_obstacles("raycast");
  // Lower than the sensors: no ray meets it.
  scene.arena.obstacles.push_back(
      test::box_obstacle("step", "test_board", {0.1, 0.1, 0.02}, -0.2, 0.2, 0.0));
  expect_same_hits(scene, 20000);
}

TEST(PlanarScenery, AFanIsItsRaysAndOnlyItsHeightsAndHorizontalRaysAreCast) {
  const Scene scene = test::scene_with_ray_model("raycast");
  const double z = scene.robot.ir[0].z_m;
  const PlanarScenery planar(scene.arena, &scene.calibration.ir_ray, "test", {z});
  Rng rng(9, 0);
  for (int k = 0; k < 200; ++k) {
    const double r = 0.36 + 0.035 * rng.uniform01(), a = 2 * M_PI * rng.uniform01();
    const Vec3 from{r * std::cos(a), r * std::sin(a), z};
    Vec3 directions[5];
    RayHit fan[5];
    for (Vec3& d : directions) {
      const double h = 2 * M_PI * rng.uniform01();
      d = {std::cos(h), std::sin(h), 0.0};
    }
    planar.cast_fan(from, directions, 5, 0.12, fan);
    for (int j = 0; j < 5; ++j) {
      const RayHit one = planar.cast(from, directions[j], 0.12);
      EXPECT_EQ(fan[j].hit, one.hit);
      EXPECT_EQ(fan[j].distance_m, one.distance_m);
    }
  }
  EXPECT_THROW(planar.cast({0.0, 0.0, z + 0.001}, {1.0, 0.0, 0.0}, 0.12), std::logic_error);
  EXPECT_THROW(planar.cast({0.0, 0.0, z}, {0.6, 0.0, 0.8}, 0.12), std::logic_error);
}

}  // namespace
}  // namespace foresight
