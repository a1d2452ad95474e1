#pragma once
/// \file The random number generator of a rollout: xoshiro256++ (Blackman and Vigna), seeded
/// through SplitMix64 from (seed, stream). Its output is fixed by the algorithm on every platform
/// and compiler, unlike std:: distributions, so a seed fixes the result bit for bit.
#include <cmath>
#include <cstdint>
#if defined(__SSE2__) && defined(__x86_64__)
#include <emmintrin.h>
#endif

namespace foresight {

/// A small, fast generator owned by one rollout; never shared between threads.
class Rng {
 public:
  /// Stream `stream` of seed `seed`: rollout i of a prediction uses stream i.
  Rng(std::uint64_t seed, std::uint64_t stream) {
    std::uint64_t h = seed;
    std::uint64_t x = splitmix64(h) + stream * 0xD1B54A32D192ED03ULL;
    for (auto& s : s_) s = splitmix64(x);
  }

  /// 64 random bits.
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // The conversions go through int64 (the values fit): one instruction, unlike uint64's.
  /// Uniform in [0, 1), 53 random bits.
  double uniform01() {
    return static_cast<double>(static_cast<std::int64_t>(next() >> 11)) * 0x1.0p-53;
  }
  /// Two independent uniforms in [-1, 1) from one 64-bit draw, 32 random bits each (exactly
  /// 2 u - 1 for u = n 2^-32): for noise whose amplitude makes a resolution of 2^-31 of it
  /// irrelevant (sensor readings).
  /// With SSE2 both halves convert at once: flipping each half's top bit makes it the signed
  /// 32-bit value n - 2^31, and (n - 2^31) 2^-31 is exactly 2 u - 1 (the same bits).
  void symmetric_pair(double& a, double& b) {
    const std::uint64_t x = next();
#if defined(__SSE2__) && defined(__x86_64__)
    const __m128i halves = _mm_cvtsi64_si128(static_cast<long long>(x ^ 0x8000000080000000ULL));
    const __m128d u = _mm_mul_pd(_mm_cvtepi32_pd(halves), _mm_set1_pd(0x1.0p-31));
    _mm_storel_pd(&a, u);
    _mm_storeh_pd(&b, u);
#else
    a = static_cast<double>(static_cast<std::int64_t>(x & 0xFFFFFFFFULL)) * 0x1.0p-31 - 1.0;
    b = static_cast<double>(static_cast<std::int64_t>(x >> 32)) * 0x1.0p-31 - 1.0;
#endif
  }
  /// Standard normal, by the Marsaglia polar method (two uniforms per try, one value kept, so
  /// the stream depends only on the calls made).
  double normal() {
    for (;;) {
      const double u = 2.0 * uniform01() - 1.0, v = 2.0 * uniform01() - 1.0;
      const double s = u * u + v * v;
      if (s > 0.0 && s < 1.0) return u * std::sqrt(-2.0 * std::log(s) / s);
    }
  }
  /// Uniform in [-half_width, half_width).
  double uniform_symmetric(double half_width) { return half_width * (2.0 * uniform01() - 1.0); }

 private:
  template <int N>
  friend class RngLanes;  // N generators side by side (src/core/rng_lanes.hpp), the same draws
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  std::uint64_t s_[4];
};

/// The streams of a seed. Rollout stream s (rollout i of a prediction is s = i) draws its
/// step-by-step noise from stream s itself and every other kind of draw from a stream offset
/// from s by one of these constants, so that no kind of draw moves another's stream: a rollout
/// without start uncertainty, process noise or faults draws the numbers it draws with them.
/// What a rollout draws before its first step, and its wheel gains' drift (rollout_draw.hpp).
inline constexpr std::uint64_t kSideStreamOffset = std::uint64_t(1) << 63;
/// The noise of IR noise faults (control/fault_runtime.hpp).
inline constexpr std::uint64_t kFaultStreamOffset = std::uint64_t(1) << 62;
/// Student-t gains' Gamma draws, which take as many numbers as they need (rollout_draw.hpp).
inline constexpr std::uint64_t kTailStreamOffset = kSideStreamOffset + kFaultStreamOffset;
/// A synthetic recording's tracking noise (sim/synthetic_run.cpp): this stream itself, below
/// its one rollout's (stream 0) offset streams.
inline constexpr std::uint64_t kRecordingStream = std::uint64_t(1) << 61;

}  // namespace foresight
