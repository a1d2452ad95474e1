#include "foresight/control/fault.hpp"

#include <gtest/gtest.h>

#include "foresight/core/error.hpp"

namespace foresight {
namespace {

TEST(Fault, ScalesTheLeftCommandAndRoundsAgain) {
  const WheelFault fault{0.85, 1.0};
  EXPECT_EQ(apply_fault({200, 200}, fault), (WheelCommand{170, 200}));
  EXPECT_EQ(apply_fault({-462, 531}, fault), (WheelCommand{-393, 531}));  // -392.7 -> -393
  EXPECT_EQ(apply_fault({10, 10}, fault), (WheelCommand{9, 10}));         // 8.5 -> 9
  EXPECT_EQ(apply_fault({-10, 10}, fault), (WheelCommand{-9, 10}));       // -8.5 -> -9
  EXPECT_EQ(apply_fault({123, -77}, WheelFault{}), (WheelCommand{123, -77}));
  EXPECT_EQ(apply_fault({200, 200}, WheelFault{1.0, 0.5}), (WheelCommand{200, 100}));
}

TEST(Fault, ParsesDescriptionsAndRefusesBadOnes) {
  EXPECT_TRUE(parse_fault("").healthy());
  EXPECT_TRUE(parse_fault("none").healthy());
  EXPECT_DOUBLE_EQ(parse_fault("left=0.85").left_scale, 0.85);
  const WheelFault both = parse_fault("left=0.9,right=0.8");
  EXPECT_DOUBLE_EQ(both.left_scale, 0.9);
  EXPECT_DOUBLE_EQ(both.right_scale, 0.8);
  EXPECT_THROW(parse_fault("left"), InputError);
  EXPECT_THROW(parse_fault("middle=0.5"), InputError);
  EXPECT_THROW(parse_fault("left=abc"), InputError);
  EXPECT_THROW(parse_fault("left=0.8x"), InputError);
  EXPECT_THROW(parse_fault("left=-1"), InputError);
  EXPECT_THROW(parse_fault("left=nan"), InputError);
}

}  // namespace
}  // namespace foresight
