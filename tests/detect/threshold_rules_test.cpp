// The rules the detection verbs share for their thresholds (detector.hpp): when a fixed default
// threshold is applied outside what it was measured for, and the decision region a figure draws.
#include <gtest/gtest.h>

#include <cmath>

#include "foresight/detect/detector.hpp"

namespace foresight {
namespace {

TEST(ThresholdRules, AFixedDefaultHoldsForTheMinimalFidelityAtTenSecondsOnly) {
  const auto caveat = [](DetectionScore s, bool given, double period, const char* preset) {
    return default_threshold_caveat(s, 0.07, given, period, preset, preset);
  };
  EXPECT_EQ(caveat(DetectionScore::distance, false, 10.0, "minimal"), "");
  EXPECT_EQ(caveat(DetectionScore::distance, true, 5.0, "raycast"), "");   // given: the user's
  EXPECT_EQ(caveat(DetectionScore::surprise, false, 5.0, "raycast"), "");  // set by a rate
  const std::string m = caveat(DetectionScore::smoothed, false, 5.0, "minimal");
  EXPECT_NE(m.find("the default smoothed threshold 0.07 was measured for the minimal fidelity at "
                   "a 10 s period, not for minimal at 5 s"),
            std::string::npos)
      << m;
  EXPECT_NE(caveat(DetectionScore::mahalanobis, false, 10.0, "dynamic"), "");
}

TEST(ThresholdRules, TheDecisionRegionIsTheThresholdAppliedOrTheOtherKindsDefault) {
  const DecisionRegion d = decision_region(DetectionScore::distance, 0.05, 0.07, 40.0);
  EXPECT_EQ(d.circle_threshold_m, 0.05);
  EXPECT_EQ(d.ellipse_threshold, 40.0);
  const DecisionRegion m = decision_region(DetectionScore::mahalanobis, 12.0, 0.07, 40.0);
  EXPECT_EQ(m.circle_threshold_m, 0.07);
  EXPECT_EQ(m.ellipse_threshold, 12.0);
  // The surprise of p = 1 %: a Gaussian's ellipse holding 99 % of it, squared radius 2 ln 100.
  const DecisionRegion u = decision_region(DetectionScore::surprise, 2.0, 0.07, 40.0);
  EXPECT_EQ(u.circle_threshold_m, 0.07);
  EXPECT_NEAR(u.ellipse_threshold * u.ellipse_threshold, 2.0 * std::log(100.0), 1e-12);
}

}  // namespace
}  // namespace foresight
