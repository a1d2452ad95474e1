// The rollouts' random number generator (core/rng.hpp): its uniform pairs are exactly the
// documented 2 u - 1 of each 32-bit half, whichever instruction set converts them.
#include "core/rng.hpp"

#include <gtest/gtest.h>

#include <cstdint>

#include "support/test_support.hpp"

namespace foresight {
namespace {

using test::double_bits;

TEST(Rng, SymmetricPairIsTwiceEachHalfsUniformLessOne) {
  Rng paired(3, 5), raw(3, 5);
  int negative = 0;
  for (int k = 0; k < 100000; ++k) {
    double a, b;
    paired.symmetric_pair(a, b);
    const std::uint64_t x = raw.next();
    const double u_low = double(std::uint32_t(x)) / 4294967296.0;
    const double u_high = double(std::uint32_t(x >> 32)) / 4294967296.0;
    ASSERT_EQ(double_bits(a), double_bits(2.0 * u_low - 1.0)) << "draw " << k;
    ASSERT_EQ(double_bits(b), double_bits(2.0 * u_high - 1.0)) << "draw " << k;
    negative += (a < 0.0) + (b < 0.0);
  }
  EXPECT_NEAR(negative / 200000.0, 0.5, 0.01);
}

}  // namespace
}  // namespace foresight
