#pragma once
// N doubles, one per rollout lane, operated on together. Each operation is the IEEE operation on
// each lane alone (no fused multiply-add, no reassociation), so a lane's bits do not depend on
// whether it runs alone or beside another. With SSE2 two lanes take one instruction; with AVX2
// four, and eight take two side by side, in code compiled for it (FORESIGHT_AVX2 functions,
// chosen at run time where the CPU has it: cpu_has_avx2()).
#include <cmath>
#include <cstddef>
#if defined(__SSE2__) && defined(__x86_64__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
/// Code for AVX2 alone: not FMA, so no multiply and add is ever fused into one rounding.
#define FORESIGHT_AVX2 __attribute__((target("avx2")))
#define FORESIGHT_HAS_AVX2_LANES 1
#else
#define FORESIGHT_HAS_AVX2_LANES 0
#endif

namespace foresight {

/// A value that is the same in every lane, stored twice so that two lanes load it in one
/// instruction (SSE2 has no load-and-broadcast).
struct Splat {
  alignas(16) double v[2] = {0.0, 0.0};
  Splat() = default;
  explicit Splat(double x) : v{x, x} {}
  double value() const { return v[0]; }
};

/// N lanes, one operation at a time on each.
template <int N>
struct Lanes {
  static_assert(N >= 1 && N <= 2, "a Splat holds two lanes; four are Lanes<4> for AVX2");
  /// A comparison's result, lane by lane.
  struct Mask {
    bool m[N];
  };
  double v[N];

  Lanes() = default;
  explicit Lanes(double all) {
    for (double& x : v) x = all;
  }
  explicit Lanes(const Splat& all) {
    for (int r = 0; r < N; ++r) v[r] = all.v[r];
  }
  static Lanes of(const double (&x)[N]) {
    Lanes l;
    for (int r = 0; r < N; ++r) l.v[r] = x[r];
    return l;
  }
  double operator[](int r) const { return v[r]; }

  template <class F>
  static Lanes each(Lanes a, Lanes b, F f) {
    for (int r = 0; r < N; ++r) a.v[r] = f(a.v[r], b.v[r]);
    return a;
  }
  template <class F>
  static Mask compare(Lanes a, Lanes b, F f) {
    Mask m;
    for (int r = 0; r < N; ++r) m.m[r] = f(a.v[r], b.v[r]);
    return m;
  }
  friend Lanes operator+(Lanes a, Lanes b) {
    return each(a, b, [](double x, double y) { return x + y; });
  }
  friend Lanes operator-(Lanes a, Lanes b) {
    return each(a, b, [](double x, double y) { return x - y; });
  }
  friend Lanes operator*(Lanes a, Lanes b) {
    return each(a, b, [](double x, double y) { return x * y; });
  }
  friend Mask operator<(Lanes a, Lanes b) {
    return compare(a, b, [](double x, double y) { return x < y; });
  }
  friend Mask operator>(Lanes a, Lanes b) {
    return compare(a, b, [](double x, double y) { return x > y; });
  }
  friend Mask operator<=(Lanes a, Lanes b) {
    return compare(a, b, [](double x, double y) { return x <= y; });
  }
  friend Mask operator>=(Lanes a, Lanes b) {
    return compare(a, b, [](double x, double y) { return x >= y; });
  }
  /// a < b ? a : b and a > b ? a : b, lane by lane (b where they are equal or either is NaN:
  /// SSE2's minpd and maxpd).
  friend Lanes minimum(Lanes a, Lanes b) {
    return each(a, b, [](double x, double y) { return x < y ? x : y; });
  }
  friend Lanes maximum(Lanes a, Lanes b) {
    return each(a, b, [](double x, double y) { return x > y ? x : y; });
  }
  /// Each lane rounded towards zero to a whole number, for |x| < 2^31 (through int32, as a cast
  /// does: -0.5 gives +0).
  friend Lanes truncate(Lanes a) {
    for (double& x : a.v) x = static_cast<double>(static_cast<int>(x));
    return a;
  }
  /// Not a < b: true where either is NaN.
  friend Mask not_less(Lanes a, Lanes b) {
    return compare(a, b, [](double x, double y) { return !(x < y); });
  }
  /// Bit r set where lane r's mask is.
  friend int bits(Mask m) {
    int b = 0;
    for (int r = 0; r < N; ++r) b |= m.m[r] ? 1 << r : 0;
    return b;
  }
  friend Lanes select(Mask m, Lanes a, Lanes b) {
    for (int r = 0; r < N; ++r) a.v[r] = m.m[r] ? a.v[r] : b.v[r];
    return a;
  }
  /// sqrt(q) - p where c < 0, else 0; a lane where c >= 0 (or NaN) never takes its root.
  friend Lanes root_minus_where_negative(Lanes c, Lanes q, Lanes p) {
    for (int r = 0; r < N; ++r) c.v[r] = c.v[r] < 0.0 ? std::sqrt(q.v[r]) - p.v[r] : 0.0;
    return c;
  }
  /// Row k of a table of rows of four doubles in each lane, for whole numbers 0 <= k < 2^31:
  /// column[j] holds table[4 k + j].
  friend void table_row4(const double* table, Lanes k, Lanes (&column)[4]) {
    for (int r = 0; r < N; ++r) {
      const double* row = table + std::ptrdiff_t{4} * static_cast<int>(k.v[r]);
      for (int j = 0; j < 4; ++j) column[j].v[r] = row[j];
    }
  }
};

#if defined(__SSE2__) && defined(__x86_64__)
/// Two lanes in one SSE2 register.
template <>
struct Lanes<2> {
  struct Mask {
    __m128d m;
  };
  __m128d v;

  Lanes() = default;
  explicit Lanes(double all) : v(_mm_set1_pd(all)) {}
  explicit Lanes(const Splat& all) : v(_mm_load_pd(all.v)) {}
  explicit Lanes(__m128d x) : v(x) {}
  static Lanes of(const double (&x)[2]) { return Lanes(_mm_set_pd(x[1], x[0])); }
  double operator[](int r) const {
    return r == 0 ? _mm_cvtsd_f64(v) : _mm_cvtsd_f64(_mm_unpackhi_pd(v, v));
  }

  friend Lanes operator+(Lanes a, Lanes b) { return Lanes(_mm_add_pd(a.v, b.v)); }
  friend Lanes operator-(Lanes a, Lanes b) { return Lanes(_mm_sub_pd(a.v, b.v)); }
  friend Lanes operator*(Lanes a, Lanes b) { return Lanes(_mm_mul_pd(a.v, b.v)); }
  friend Mask operator<(Lanes a, Lanes b) { return {_mm_cmplt_pd(a.v, b.v)}; }
  friend Mask operator>(Lanes a, Lanes b) { return {_mm_cmpgt_pd(a.v, b.v)}; }
  friend Mask operator<=(Lanes a, Lanes b) { return {_mm_cmple_pd(a.v, b.v)}; }
  friend Mask operator>=(Lanes a, Lanes b) { return {_mm_cmpge_pd(a.v, b.v)}; }
  friend Mask not_less(Lanes a, Lanes b) { return {_mm_cmpnlt_pd(a.v, b.v)}; }
  friend Lanes minimum(Lanes a, Lanes b) { return Lanes(_mm_min_pd(a.v, b.v)); }
  friend Lanes maximum(Lanes a, Lanes b) { return Lanes(_mm_max_pd(a.v, b.v)); }
  friend Lanes truncate(Lanes a) { return Lanes(_mm_cvtepi32_pd(_mm_cvttpd_epi32(a.v))); }
  friend int bits(Mask m) { return _mm_movemask_pd(m.m); }
  friend Lanes select(Mask m, Lanes a, Lanes b) {
    return Lanes(_mm_or_pd(_mm_and_pd(m.m, a.v), _mm_andnot_pd(m.m, b.v)));
  }
  /// Both roots in one instruction; a lane that does not take its root may compute a NaN
  /// there, which the mask discards (floating-point exceptions stay masked).
  friend Lanes root_minus_where_negative(Lanes c, Lanes q, Lanes p) {
    const __m128d negative = _mm_cmplt_pd(c.v, _mm_setzero_pd());
    return Lanes(_mm_and_pd(negative, _mm_sub_pd(_mm_sqrt_pd(q.v), p.v)));
  }
  /// Each lane's row as two pairs, transposed.
  friend void table_row4(const double* table, Lanes k, Lanes (&column)[4]) {
    const __m128i i = _mm_cvttpd_epi32(k.v);
    const double* row0 = table + std::ptrdiff_t{4} * _mm_cvtsi128_si32(i);
    const double* row1 = table + std::ptrdiff_t{4} * _mm_cvtsi128_si32(_mm_srli_si128(i, 4));
    const __m128d a0 = _mm_loadu_pd(row0), b0 = _mm_loadu_pd(row0 + 2);
    const __m128d a1 = _mm_loadu_pd(row1), b1 = _mm_loadu_pd(row1 + 2);
    column[0] = Lanes(_mm_unpacklo_pd(a0, a1));
    column[1] = Lanes(_mm_unpackhi_pd(a0, a1));
    column[2] = Lanes(_mm_unpacklo_pd(b0, b1));
    column[3] = Lanes(_mm_unpackhi_pd(b0, b1));
  }
};
#endif

#if FORESIGHT_HAS_AVX2_LANES
/// Whether this CPU runs AVX2 code.
inline bool cpu_has_avx2() { return __builtin_cpu_supports("avx2"); }

/// Four lanes in one AVX register, for FORESIGHT_AVX2 code only. The comparisons are those of
/// the SSE2 lanes: ordered (false on NaN), but not_less unordered (true on NaN).
template <>
struct Lanes<4> {
  struct Mask {
    __m256d m;
  };
  __m256d v;

  Lanes() = default;
  FORESIGHT_AVX2 explicit Lanes(double all) : v(_mm256_set1_pd(all)) {}
  FORESIGHT_AVX2 explicit Lanes(const Splat& all) : v(_mm256_broadcast_sd(all.v)) {}
  FORESIGHT_AVX2 explicit Lanes(__m256d x) : v(x) {}
  FORESIGHT_AVX2 static Lanes of(const double (&x)[4]) { return Lanes(_mm256_loadu_pd(x)); }
  FORESIGHT_AVX2 double operator[](int r) const {
    alignas(32) double lane[4];
    _mm256_store_pd(lane, v);
    return lane[r];
  }

  FORESIGHT_AVX2 friend Lanes operator+(Lanes a, Lanes b) { return Lanes(_mm256_add_pd(a.v, b.v)); }
  FORESIGHT_AVX2 friend Lanes operator-(Lanes a, Lanes b) { return Lanes(_mm256_sub_pd(a.v, b.v)); }
  FORESIGHT_AVX2 friend Lanes operator*(Lanes a, Lanes b) { return Lanes(_mm256_mul_pd(a.v, b.v)); }
  FORESIGHT_AVX2 friend Mask operator<(Lanes a, Lanes b) {
    return {_mm256_cmp_pd(a.v, b.v, _CMP_LT_OQ)};
  }
  FORESIGHT_AVX2 friend Mask operator>(Lanes a, Lanes b) {
    return {_mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ)};
  }
  FORESIGHT_AVX2 friend Mask operator<=(Lanes a, Lanes b) {
    return {_mm256_cmp_pd(a.v, b.v, _CMP_LE_OQ)};
  }
  FORESIGHT_AVX2 friend Mask operator>=(Lanes a, Lanes b) {
    return {_mm256_cmp_pd(a.v, b.v, _CMP_GE_OQ)};
  }
  FORESIGHT_AVX2 friend Mask not_less(Lanes a, Lanes b) {
    return {_mm256_cmp_pd(a.v, b.v, _CMP_NLT_UQ)};
  }
  FORESIGHT_AVX2 friend Lanes minimum(Lanes a, Lanes b) { return Lanes(_mm256_min_pd(a.v, b.v)); }
  FORESIGHT_AVX2 friend Lanes maximum(Lanes a, Lanes b) { return Lanes(_mm256_max_pd(a.v, b.v)); }
  FORESIGHT_AVX2 friend Lanes truncate(Lanes a) {
    return Lanes(_mm256_cvtepi32_pd(_mm256_cvttpd_epi32(a.v)));
  }
  FORESIGHT_AVX2 friend int bits(Mask m) { return _mm256_movemask_pd(m.m); }
  FORESIGHT_AVX2 friend Lanes select(Mask m, Lanes a, Lanes b) {
    return Lanes(_mm256_blendv_pd(b.v, a.v, m.m));
  }
  /// The four roots in one instruction, as Lanes<2>'s two.
  FORESIGHT_AVX2 friend Lanes root_minus_where_negative(Lanes c, Lanes q, Lanes p) {
    const __m256d negative = _mm256_cmp_pd(c.v, _mm256_setzero_pd(), _CMP_LT_OQ);
    return Lanes(_mm256_and_pd(negative, _mm256_sub_pd(_mm256_sqrt_pd(q.v), p.v)));
  }
  /// Each lane's row in one load, the four transposed (cheaper than four gathers).
  FORESIGHT_AVX2 friend void table_row4(const double* table, Lanes k, Lanes (&column)[4]) {
    const __m128i i = _mm256_cvttpd_epi32(k.v);
    const __m256d r0 = _mm256_loadu_pd(table + std::ptrdiff_t{4} * _mm_cvtsi128_si32(i)),
                  r1 = _mm256_loadu_pd(table + std::ptrdiff_t{4} * _mm_extract_epi32(i, 1)),
                  r2 = _mm256_loadu_pd(table + std::ptrdiff_t{4} * _mm_extract_epi32(i, 2)),
                  r3 = _mm256_loadu_pd(table + std::ptrdiff_t{4} * _mm_extract_epi32(i, 3));
    // (r0[0], r1[0], r0[2], r1[2]), (r0[1], r1[1], r0[3], r1[3]), and the same of r2 and r3.
    const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1),
                  t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
    column[0] = Lanes(_mm256_permute2f128_pd(t0, t2, 0x20));
    column[1] = Lanes(_mm256_permute2f128_pd(t1, t3, 0x20));
    column[2] = Lanes(_mm256_permute2f128_pd(t0, t2, 0x31));
    column[3] = Lanes(_mm256_permute2f128_pd(t1, t3, 0x31));
  }
};

/// Eight lanes as two groups of four (FORESIGHT_AVX2 code only): each operation is the two
/// groups' instructions side by side, which the core runs in parallel while it would wait on
/// one group's chain of dependent operations.
template <>
struct Lanes<8> {
  using Half = Lanes<4>;
  struct Mask {
    Half::Mask lo, hi;
  };
  Half lo, hi;  // lanes 0-3 and 4-7

  Lanes() = default;
  FORESIGHT_AVX2 explicit Lanes(double all) : lo(all), hi(lo) {}
  FORESIGHT_AVX2 explicit Lanes(const Splat& all) : lo(all), hi(lo) {}
  FORESIGHT_AVX2 Lanes(Half low, Half high) : lo(low), hi(high) {}
  FORESIGHT_AVX2 static Lanes of(const double (&x)[8]) {
    return {Half(_mm256_loadu_pd(x)), Half(_mm256_loadu_pd(x + 4))};
  }
  FORESIGHT_AVX2 double operator[](int r) const { return r < 4 ? lo[r] : hi[r - 4]; }

  FORESIGHT_AVX2 friend Lanes operator+(Lanes a, Lanes b) { return {a.lo + b.lo, a.hi + b.hi}; }
  FORESIGHT_AVX2 friend Lanes operator-(Lanes a, Lanes b) { return {a.lo - b.lo, a.hi - b.hi}; }
  FORESIGHT_AVX2 friend Lanes operator*(Lanes a, Lanes b) { return {a.lo * b.lo, a.hi * b.hi}; }
  FORESIGHT_AVX2 friend Mask operator<(Lanes a, Lanes b) { return {a.lo < b.lo, a.hi < b.hi}; }
  FORESIGHT_AVX2 friend Mask operator>(Lanes a, Lanes b) { return {a.lo > b.lo, a.hi > b.hi}; }
  FORESIGHT_AVX2 friend Mask operator<=(Lanes a, Lanes b) { return {a.lo <= b.lo, a.hi <= b.hi}; }
  FORESIGHT_AVX2 friend Mask operator>=(Lanes a, Lanes b) { return {a.lo >= b.lo, a.hi >= b.hi}; }
  FORESIGHT_AVX2 friend Mask not_less(Lanes a, Lanes b) {
    return {not_less(a.lo, b.lo), not_less(a.hi, b.hi)};
  }
  FORESIGHT_AVX2 friend int bits(Mask m) { return bits(m.lo) | bits(m.hi) << 4; }
  FORESIGHT_AVX2 friend Lanes select(Mask m, Lanes a, Lanes b) {
    return {select(m.lo, a.lo, b.lo), select(m.hi, a.hi, b.hi)};
  }
  FORESIGHT_AVX2 friend Lanes minimum(Lanes a, Lanes b) {
    return {minimum(a.lo, b.lo), minimum(a.hi, b.hi)};
  }
  FORESIGHT_AVX2 friend Lanes maximum(Lanes a, Lanes b) {
    return {maximum(a.lo, b.lo), maximum(a.hi, b.hi)};
  }
  FORESIGHT_AVX2 friend Lanes truncate(Lanes a) { return {truncate(a.lo), truncate(a.hi)}; }
  FORESIGHT_AVX2 friend Lanes root_minus_where_negative(Lanes c, Lanes q, Lanes p) {
    return {root_minus_where_negative(c.lo, q.lo, p.lo),
            root_minus_where_negative(c.hi, q.hi, p.hi)};
  }
  FORESIGHT_AVX2 friend void table_row4(const double* table, Lanes k, Lanes (&column)[4]) {
    Half low[4], high[4];
    table_row4(table, k.lo, low);
    table_row4(table, k.hi, high);
    for (int j = 0; j < 4; ++j) column[j] = {low[j], high[j]};
  }
};
#endif

/// The lanes whose lane r is value(r): N values of N rollouts, e.g. one per rollout's record.
template <int N, class Value>
inline Lanes<N> lanes_of(Value value) {
  double x[N];
  for (int r = 0; r < N; ++r) x[r] = value(r);
  return Lanes<N>::of(x);
}

}  // namespace foresight
