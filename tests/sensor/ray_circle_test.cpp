#include "sensor/ray_circle.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace foresight {
namespace {

TEST(RayCircle, MeetsTheCircleWhereAPointOnItLiesOnTheRay) {
  // Rays from (0.01, -0.02) in many directions against a circle of radius 35.5 mm at (0.1, 0.03).
  const double ox = 0.01, oy = -0.02, cx = 0.1, cy = 0.03, r = 0.0355;
  int hits = 0;
  for (int k = 0; k < 360; ++k) {
    const double th = k * M_PI / 180.0, ux = std::cos(th), uy = std::sin(th);
    const ray_circle::Hit<double> h = ray_circle::hit(ox, oy, ux, uy, cx, cy, r);
    // Whether the ray's line passes within r of the centre, ahead of the origin.
    const double along = ux * (cx - ox) + uy * (cy - oy);
    const double across = ux * (cy - oy) - uy * (cx - ox);
    ASSERT_EQ(h.hit, std::abs(across) < r && along > 0.0) << k;
    if (!h.hit) continue;
    ++hits;
    const double px = ox + h.distance_m * ux, py = oy + h.distance_m * uy;
    EXPECT_NEAR(std::hypot(px - cx, py - cy), r, 1e-12) << k;
    // Cosine of the angle between the reversed ray and the outward normal at the hit point.
    EXPECT_NEAR(h.cos_incidence, -(ux * (px - cx) + uy * (py - cy)) / r, 1e-9) << k;
    EXPECT_GT(h.cos_incidence, 0.0);
    EXPECT_LE(h.cos_incidence, 1.0);
  }
  EXPECT_GT(hits, 10);
  EXPECT_LT(hits, 90);
}

TEST(RayCircle, AlongTheCentreItIsFaceOnAtTheNearestPoint) {
  const auto h = ray_circle::hit(0.0, 0.0, 1.0, 0.0, 0.05, 0.0, 0.0355);
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance_m, 0.05 - 0.0355, 1e-15);
  EXPECT_DOUBLE_EQ(h.cos_incidence, 1.0);
  // Pointing away, grazing, or starting inside: no hit.
  EXPECT_FALSE(ray_circle::hit(0.0, 0.0, -1.0, 0.0, 0.05, 0.0, 0.0355).hit);
  EXPECT_FALSE(ray_circle::hit(0.0, 0.0355, 1.0, 0.0, 0.05, 0.0, 0.0355).hit);
  EXPECT_FALSE(ray_circle::hit(0.04, 0.0, 1.0, 0.0, 0.05, 0.0, 0.0355).hit);
}

}  // namespace
}  // namespace foresight
