#include "foresight/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace foresight {
namespace {

TEST(RayCircle, FromTheCentreEveryDirectionMeetsTheRadius) {
  for (double a = -3.0; a < 3.2; a += 0.25)
    EXPECT_NEAR(ray_circle_distance(0, 0, std::cos(a), std::sin(a), 0.4), 0.4, 1e-15);
}

TEST(RayCircle, OffCentreRaysMatchTheChordGeometry) {
  // From (0.3, 0) straight out (+x) the wall is 0.1 away; straight in (-x) it is 0.7 away.
  EXPECT_NEAR(ray_circle_distance(0.3, 0, 1, 0, 0.4), 0.1, 1e-15);
  EXPECT_NEAR(ray_circle_distance(0.3, 0, -1, 0, 0.4), 0.7, 1e-15);
  // Perpendicular to the radius: half chord sqrt(R^2 - d^2).
  EXPECT_NEAR(ray_circle_distance(0.3, 0, 0, 1, 0.4), std::sqrt(0.16 - 0.09), 1e-15);
  // A 45 degree ray from (0.2, -0.2), the recorded start: perpendicular to the radius too.
  const double u = std::sqrt(0.5);
  EXPECT_NEAR(ray_circle_distance(0.2, -0.2, u, u, 0.4), std::sqrt(0.16 - 0.08), 1e-15);
}

TEST(RayCircle, NearTheWallIsAccurate) {
  // 1 micrometre from the wall, heading outwards: no cancellation error.
  EXPECT_NEAR(ray_circle_distance(0.399999, 0, 1, 0, 0.4), 1e-6, 1e-15);
}

TEST(RayCircle, OnOrOutsideTheWallIsZero) {
  EXPECT_EQ(ray_circle_distance(0.4, 0, 1, 0, 0.4), 0.0);
  EXPECT_EQ(ray_circle_distance(0.5, 0, -1, 0, 0.4), 0.0);
}

}  // namespace
}  // namespace foresight
