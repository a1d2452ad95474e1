#pragma once
// Helpers shared by the bench suite's tests.
#include "suite/bench_suite.hpp"

namespace foresight::test {

/// Settings whose speed measurement is as short as the suite allows (two rollouts of 0.1 s on
/// one thread, once), for tests of what the suite reports rather than of its speed.
inline BenchSettings quick_speed_settings() {
  BenchSettings s;
  s.speed_samples = 2;
  s.speed_horizon_s = 0.1;
  s.speed_threads = {1};
  s.min_timing_s = 0.0;
  return s;
}

}  // namespace foresight::test
