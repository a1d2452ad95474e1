#pragma once
// N rollouts' generators side by side, one per lane (core/lanes.hpp): lane r draws exactly the
// numbers its Rng would, in the same order. With SSE2 two generators step in one register's
// 64-bit halves, with AVX2 (FORESIGHT_AVX2 code) four; xoshiro256++ is additions, shifts and
// exclusive ors, which are the same bits in any width.
#include <array>
#include <cstdint>

#include "core/lanes.hpp"
#include "foresight/core/rng.hpp"

namespace foresight {

/// N generators, one per lane.
template <int N>
class RngLanes {
 public:
  explicit RngLanes(const std::array<Rng, N>& lanes) : rng_(lanes) {}
  /// Lane r's generator as it stands, and putting it back (after drawing from it alone).
  Rng lane(int r) const { return rng_[r]; }
  void set_lane(int r, const Rng& rng) { rng_[r] = rng; }
  /// Rng::symmetric_pair in every lane: lane r of `a` and `b` are its two uniforms.
  void symmetric_pair(Lanes<N>& a, Lanes<N>& b) {
    double x[N], y[N];
    for (int r = 0; r < N; ++r) rng_[r].symmetric_pair(x[r], y[r]);
    a = Lanes<N>::of(x);
    b = Lanes<N>::of(y);
  }

 private:
  std::array<Rng, N> rng_;
};

#if defined(__SSE2__) && defined(__x86_64__)
/// Two generators in SSE2 registers: state word j of both in s_[j].
template <>
class RngLanes<2> {
 public:
  explicit RngLanes(const std::array<Rng, 2>& lanes) {
    for (int j = 0; j < 4; ++j) {
      s_[j] = _mm_set_epi64x(static_cast<long long>(lanes[1].s_[j]),
                             static_cast<long long>(lanes[0].s_[j]));
    }
  }
  Rng lane(int r) const {
    Rng rng(0, 0);
    for (int j = 0; j < 4; ++j) rng.s_[j] = word(s_[j], r);
    return rng;
  }
  void set_lane(int r, const Rng& rng) {
    for (int j = 0; j < 4; ++j) {
      const std::uint64_t other = word(s_[j], 1 - r);
      s_[j] =
          r == 0 ? _mm_set_epi64x(static_cast<long long>(other), static_cast<long long>(rng.s_[j]))
                 : _mm_set_epi64x(static_cast<long long>(rng.s_[j]), static_cast<long long>(other));
    }
  }
  /// The 32-bit halves of each lane's draw, their top bits flipped (Rng::symmetric_pair), are
  /// (lo0, hi0, lo1, hi1); shuffled to (lo0, lo1, hi0, hi1), each pair converts at once.
  void symmetric_pair(Lanes<2>& a, Lanes<2>& b) {
    const __m128i x =
        _mm_xor_si128(next(), _mm_set1_epi64x(static_cast<long long>(0x8000000080000000ULL)));
    const __m128i lows_highs = _mm_shuffle_epi32(x, _MM_SHUFFLE(3, 1, 2, 0));
    const __m128d scale = _mm_set1_pd(0x1.0p-31);
    a = Lanes<2>(_mm_mul_pd(_mm_cvtepi32_pd(lows_highs), scale));
    b = Lanes<2>(_mm_mul_pd(_mm_cvtepi32_pd(_mm_unpackhi_epi64(lows_highs, lows_highs)), scale));
  }

 private:
  static std::uint64_t word(__m128i x, int r) {
    return static_cast<std::uint64_t>(_mm_cvtsi128_si64(r == 0 ? x : _mm_unpackhi_epi64(x, x)));
  }
  template <int K>
  static __m128i rotl(__m128i x) {
    return _mm_or_si128(_mm_slli_epi64(x, K), _mm_srli_epi64(x, 64 - K));
  }
  /// Rng::next in both lanes.
  __m128i next() {
    const __m128i result = _mm_add_epi64(rotl<23>(_mm_add_epi64(s_[0], s_[3])), s_[0]);
    const __m128i t = _mm_slli_epi64(s_[1], 17);
    s_[2] = _mm_xor_si128(s_[2], s_[0]);
    s_[3] = _mm_xor_si128(s_[3], s_[1]);
    s_[1] = _mm_xor_si128(s_[1], s_[2]);
    s_[0] = _mm_xor_si128(s_[0], s_[3]);
    s_[2] = _mm_xor_si128(s_[2], t);
    s_[3] = rotl<45>(s_[3]);
    return result;
  }
  __m128i s_[4];
};
#endif

#if FORESIGHT_HAS_AVX2_LANES
/// Four generators in AVX2 registers, for FORESIGHT_AVX2 code only.
template <>
class RngLanes<4> {
 public:
  FORESIGHT_AVX2 explicit RngLanes(const std::array<Rng, 4>& lanes) {
    for (int j = 0; j < 4; ++j) {
      alignas(32) std::uint64_t w[4];
      for (int r = 0; r < 4; ++r) w[r] = lanes[r].s_[j];
      s_[j] = _mm256_load_si256(reinterpret_cast<const __m256i*>(w));
    }
  }
  FORESIGHT_AVX2 Rng lane(int r) const {
    Rng rng(0, 0);
    for (int j = 0; j < 4; ++j) {
      alignas(32) std::uint64_t w[4];
      _mm256_store_si256(reinterpret_cast<__m256i*>(w), s_[j]);
      rng.s_[j] = w[r];
    }
    return rng;
  }
  FORESIGHT_AVX2 void set_lane(int r, const Rng& rng) {
    for (int j = 0; j < 4; ++j) {
      alignas(32) std::uint64_t w[4];
      _mm256_store_si256(reinterpret_cast<__m256i*>(w), s_[j]);
      w[r] = rng.s_[j];
      s_[j] = _mm256_load_si256(reinterpret_cast<const __m256i*>(w));
    }
  }
  /// The eight 32-bit halves (lo0, hi0, ..., lo3, hi3), their top bits flipped, permuted to
  /// (lo0, ..., lo3, hi0, ..., hi3): each four convert at once.
  FORESIGHT_AVX2 void symmetric_pair(Lanes<4>& a, Lanes<4>& b) {
    const __m256i x =
        _mm256_xor_si256(next(), _mm256_set1_epi64x(static_cast<long long>(0x8000000080000000ULL)));
    const __m256i lows_highs =
        _mm256_permutevar8x32_epi32(x, _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7));
    const __m256d scale = _mm256_set1_pd(0x1.0p-31);
    a = Lanes<4>(_mm256_mul_pd(_mm256_cvtepi32_pd(_mm256_castsi256_si128(lows_highs)), scale));
    b = Lanes<4>(_mm256_mul_pd(_mm256_cvtepi32_pd(_mm256_extracti128_si256(lows_highs, 1)), scale));
  }

 private:
  template <int K>
  FORESIGHT_AVX2 static __m256i rotl(__m256i x) {
    return _mm256_or_si256(_mm256_slli_epi64(x, K), _mm256_srli_epi64(x, 64 - K));
  }
  /// Rng::next in the four lanes: the two-lane step above in AVX2 instructions. It stays a copy
  /// of that step: one template for both would have to carry the AVX2 target attribute, which
  /// the SSE2 path (for CPUs without AVX2) cannot.
  FORESIGHT_AVX2 __m256i next() {
    const __m256i result = _mm256_add_epi64(rotl<23>(_mm256_add_epi64(s_[0], s_[3])), s_[0]);
    const __m256i t = _mm256_slli_epi64(s_[1], 17);
    s_[2] = _mm256_xor_si256(s_[2], s_[0]);
    s_[3] = _mm256_xor_si256(s_[3], s_[1]);
    s_[1] = _mm256_xor_si256(s_[1], s_[2]);
    s_[0] = _mm256_xor_si256(s_[0], s_[3]);
    s_[2] = _mm256_xor_si256(s_[2], t);
    s_[3] = rotl<45>(s_[3]);
    return result;
  }
  __m256i s_[4];
};

/// Eight generators as two groups of four (for Lanes<8>), for FORESIGHT_AVX2 code only.
template <>
class RngLanes<8> {
 public:
  FORESIGHT_AVX2 explicit RngLanes(const std::array<Rng, 8>& lanes)
      : lo_(half(lanes, 0)), hi_(half(lanes, 4)) {}
  FORESIGHT_AVX2 Rng lane(int r) const { return r < 4 ? lo_.lane(r) : hi_.lane(r - 4); }
  FORESIGHT_AVX2 void set_lane(int r, const Rng& rng) {
    if (r < 4) {
      lo_.set_lane(r, rng);
    } else {
      hi_.set_lane(r - 4, rng);
    }
  }
  FORESIGHT_AVX2 void symmetric_pair(Lanes<8>& a, Lanes<8>& b) {
    lo_.symmetric_pair(a.lo, b.lo);
    hi_.symmetric_pair(a.hi, b.hi);
  }

 private:
  static std::array<Rng, 4> half(const std::array<Rng, 8>& lanes, int first) {
    return {lanes[first], lanes[first + 1], lanes[first + 2], lanes[first + 3]};
  }
  RngLanes<4> lo_, hi_;
};
#endif

}  // namespace foresight
