#pragma once
// N doubles, one per rollout lane, operated on together. Each operation is the IEEE operation on
// each lane alone (no fused multiply-add, no reassociation), so a lane's bits do not depend on
// whether it runs alone or beside another. With SSE2 two lanes take one instruction; with AVX2
// four, in code compiled for it (FORESIGHT_AVX2 functions, chosen at run time where the CPU has
// it: cpu_has_avx2()).
#include <cmath>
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
  friend Mask not_less(Lanes a, Lanes b) { return {_mm_cmpnlt_pd(a.v, b.v)}; }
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
  FORESIGHT_AVX2 friend Mask not_less(Lanes a, Lanes b) {
    return {_mm256_cmp_pd(a.v, b.v, _CMP_NLT_UQ)};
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
};
#endif

}  // namespace foresight
