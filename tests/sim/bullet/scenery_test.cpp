// The shared scenery's ray casts (src/sim/bullet/scenery.hpp) against a brute-force search over
// every triangle of the arena, written here independently of the library: the azimuth bins, the
// culling of faces no sensor can face and the footprint test in front of Bullet's ray-triangle
// test must never lose the nearest surface.
#include "sim/bullet/scenery.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/rng.hpp"
#include "rollout/ir_sensors.hpp"
#include "sim/bullet/bullet_test_support.hpp"

namespace foresight {
namespace {

struct NearestHit {
  bool hit = false;
  double distance_m = INFINITY;
  double cos_incidence = 0.0;
  double reflectance = 0.0;
};

/// The nearest intersection of the segment from `o` along unit `u` up to `length` with the
/// triangles of `mesh` (Moller-Trumbore), folded into `best`: points whose barycentric
/// coordinates are all at least `edge` (negative: a little outside the triangle, as Bullet's own
/// test accepts up to 1e-4 outside).
void intersect(const TriangleMesh& mesh, double reflectance, const Vec3& o, const Vec3& u,
               double length, double edge, NearestHit& best) {
  for (const auto& t : mesh.triangles) {
    const auto &a = mesh.vertices_m[t[0]], &b = mesh.vertices_m[t[1]], &c = mesh.vertices_m[t[2]];
    const double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double p[3] = {u[1] * e2[2] - u[2] * e2[1], u[2] * e2[0] - u[0] * e2[2],
                         u[0] * e2[1] - u[1] * e2[0]};
    const double det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2];
    if (std::abs(det) < 1e-15) continue;
    const double s[3] = {o[0] - a[0], o[1] - a[1], o[2] - a[2]};
    const double bu = (s[0] * p[0] + s[1] * p[1] + s[2] * p[2]) / det;
    const double q[3] = {s[1] * e1[2] - s[2] * e1[1], s[2] * e1[0] - s[0] * e1[2],
                         s[0] * e1[1] - s[1] * e1[0]};
    const double bv = (u[0] * q[0] + u[1] * q[1] + u[2] * q[2]) / det;
    const double d = (e2[0] * q[0] + e2[1] * q[1] + e2[2] * q[2]) / det;
    if (bu < edge || bv < edge || 1.0 - bu - bv < edge || d <= 0.0 || d >= length ||
        d >= best.distance_m)
      continue;
    double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                   e1[0] * e2[1] - e1[1] * e2[0]};
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    best = {true, d, std::abs(n[0] * u[0] + n[1] * u[1] + n[2] * u[2]) / len, reflectance};
  }
}

TEST(Scenery, CastsFindTheNearestSurfaceABruteForceSearchFinds) {
  Scene scene = test::scene_with_test_obstacles("dynamic");
  // Origins anywhere a tilting robot's sensors can be: faces that cannot face them are culled.
  const RayOrigins origins = ray_origins(scene.robot, Dynamics::rigid_body);
  const Scenery scenery(scene.arena, &scene.calibration.ir_ray, "test", origins);
  const auto& rho = scene.calibration.ir_ray.reflectance;
  Rng rng(11, 0);
  int hits = 0, tilted_hits = 0, ambiguous = 0;
  constexpr int kRays = 10000;
  for (int k = 0; k < kRays; ++k) {
    // Mostly near the wall, where sensors cast most; a quarter of the rays tilted up to 30
    // degrees, as a pitching body's are.
    const double r = scenery.wall_clearance_m() * std::sqrt(rng.uniform01()),
                 a = 2 * M_PI * rng.uniform01();
    const double z =
        origins.z_min_m + (std::min(origins.z_max_m, 0.06) - origins.z_min_m) * rng.uniform01();
    const Vec3 from{r * std::cos(a), r * std::sin(a), z};
    const double heading = 2 * M_PI * rng.uniform01();
    const double tilt = k % 4 == 0 ? (rng.uniform01() - 0.5) * M_PI / 3 : 0.0;
    const Vec3 u{std::cos(tilt) * std::cos(heading), std::cos(tilt) * std::sin(heading),
                 std::sin(tilt)};
    const double length = k % 2 == 0 ? 0.12 : 0.5;
    // Triangles shrunk and grown by 1e-3 of their size: a ray whose answer differs between
    // the two grazes an edge, where the answer is a matter of tolerance.
    NearestHit expected, grazing;
    for (const WallPanel& p : scene.arena.panels) {
      intersect(p.mesh, rho.at(p.surface), from, u, length, 1e-3, expected);
      intersect(p.mesh, rho.at(p.surface), from, u, length, -1e-3, grazing);
    }
    for (const Obstacle& o : scene.arena.obstacles) {
      intersect(o.mesh, rho.at(o.surface), from, u, length, 1e-3, expected);
      intersect(o.mesh, rho.at(o.surface), from, u, length, -1e-3, grazing);
    }
    if (expected.hit != grazing.hit || expected.distance_m != grazing.distance_m) {
      ++ambiguous;
      continue;
    }
    const RayHit got = scenery.cast(from, u, length);
    ASSERT_EQ(got.hit, expected.hit) << "ray " << k;
    if (!got.hit) continue;
    ++hits;
    tilted_hits += tilt != 0.0;
    EXPECT_NEAR(got.distance_m, expected.distance_m, 1e-9) << "ray " << k;
    EXPECT_NEAR(got.cos_incidence, expected.cos_incidence, 1e-9) << "ray " << k;
    EXPECT_EQ(got.reflectance, expected.reflectance) << "ray " << k;
  }
  EXPECT_LT(ambiguous, kRays / 100);
  // Most rays reach something, tilted ones too.
  EXPECT_GT(hits, kRays / 3);
  EXPECT_GT(tilted_hits, kRays / 50);
}

}  // namespace
}  // namespace foresight
