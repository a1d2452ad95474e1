#pragma once
// Natural logarithm and exponential of N lanes at once (core/lanes.hpp), as a table lookup and
// a few multiplies and adds, inline, for loops that take several of them a step (the ray IR
// model's response: two rays in one SSE2 register). Both are within a few units in the last
// place of std::log and std::exp over the domains below (tests/core/fast_math_test.cpp), and a
// lane's bits do not depend on how many lanes run beside it: every lane takes the same IEEE
// operations in the same order (the project compiles for no FMA target, so none is fused).
// The tables' indices and the powers of two are integer work: on both lanes at once with SSE2.
// Internal to the library.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/lanes.hpp"

namespace foresight::fast {

namespace detail {
inline std::uint64_t bits_of(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}
inline double from_bits(std::uint64_t b) {
  double x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}
// ln 2 split so that k * kLn2Hi is exact for |k| < 2^21 (fdlibm's constants: kLn2Hi has 32
// significant bits).
inline constexpr double kLn2Hi = 6.93147180369123816490e-01;
inline constexpr double kLn2Lo = 1.90821492927058770002e-10;
// Adding and subtracting 1.5 * 2^52 rounds a double of magnitude below 2^51 to an integer (in
// the default rounding mode), leaving that integer in the low bits of the sum.
inline constexpr double kRoundingShift = 6755399441055744.0;
// The tables' step: 2^(j / 64) for the exponential, 1 + i / 64 for the logarithm.
inline constexpr int kSteps = 64;
inline constexpr double kSmallestNormal = 2.2250738585072014e-308;
// The exponent's bias in steps of the table: k + kBiasSteps >= 0 for every k of the domain.
inline constexpr std::int64_t kBiasSteps = std::int64_t{1023} * kSteps;

struct Tables {
  std::array<double, kSteps> exp2_fraction;     // 2^(j / 64), j = 0 .. 63
  std::array<double, kSteps + 1> node;          // 1 + i / 64, i = 0 .. 64 (exact)
  std::array<double, kSteps + 1> log_node;      // ln(1 + i / 64)
  std::array<double, kSteps + 1> inverse_node;  // 1 / (1 + i / 64)
};
inline Tables make_tables() {
  Tables t{};
  for (int j = 0; j < kSteps; ++j) t.exp2_fraction[j] = std::exp2(double(j) / kSteps);
  for (int i = 0; i <= kSteps; ++i) {
    t.node[i] = 1.0 + double(i) / kSteps;
    t.log_node[i] = std::log(t.node[i]);
    t.inverse_node[i] = 1.0 / t.node[i];
  }
  return t;
}
// Filled once, before main, by the standard library's own functions (within an ulp).
inline const Tables kTables = make_tables();

// The exponential's integer work: `shifted` = 1.5 2^52 + k holds the integer k = 64 e + j
// (e >= -1022 on the domain) in its mantissa, so that its bits less those of 1.5 2^52 are k;
// gives 2^(j / 64) and 2^e of each lane.
template <int N>
inline void exp_parts(Lanes<N> shifted, Lanes<N>& fraction, Lanes<N>& scale) {
  double f[N], s[N];
  for (int lane = 0; lane < N; ++lane) {
    const std::uint64_t k = bits_of(shifted[lane]) - bits_of(kRoundingShift);
    f[lane] = kTables.exp2_fraction[k & (kSteps - 1)];
    s[lane] = from_bits(((k + std::uint64_t{kBiasSteps}) >> 6) << 52);
  }
  fraction = Lanes<N>::of(f);
  scale = Lanes<N>::of(s);
}

// The logarithm's integer work on x >= the smallest normal number: x = 2^e m with m in [1, 2),
// and the table's node nearest m, i = round(64 (m - 1)), with its logarithm and inverse.
struct LogParts {
  double e, m, node, inverse, log_node;
};
inline LogParts log_parts(double x) {
  const std::uint64_t b = bits_of(x);
  const std::uint64_t mantissa = b & 0x000fffffffffffffULL;
  const std::uint64_t i = (mantissa + (1ULL << 45)) >> 46;  // 0 .. 64
  // e as a double: 2^52 + the biased exponent, less 2^52 + 1023 (both exact).
  const double e = from_bits((b >> 52) | 0x4330000000000000ULL) - 4503599627371519.0;
  return {e, from_bits(mantissa | 0x3ff0000000000000ULL), kTables.node[i], kTables.inverse_node[i],
          kTables.log_node[i]};
}
template <int N>
inline void log_parts(Lanes<N> x, Lanes<N>& e, Lanes<N>& m, Lanes<N>& node, Lanes<N>& inverse,
                      Lanes<N>& log_node) {
  double pe[N], pm[N], pn[N], pi[N], pl[N];
  for (int lane = 0; lane < N; ++lane) {
    const LogParts p = log_parts(x[lane]);
    pe[lane] = p.e, pm[lane] = p.m, pn[lane] = p.node, pi[lane] = p.inverse, pl[lane] = p.log_node;
  }
  e = Lanes<N>::of(pe), m = Lanes<N>::of(pm), node = Lanes<N>::of(pn);
  inverse = Lanes<N>::of(pi), log_node = Lanes<N>::of(pl);
}

#if defined(__SSE2__) && defined(__x86_64__)
// The same integer operations on both lanes of an SSE2 register at once; only the table loads
// are lane by lane.
inline __m128d load_pair(const double* table, __m128i index) {
  const int i0 = _mm_cvtsi128_si32(index), i1 = _mm_cvtsi128_si32(_mm_unpackhi_epi64(index, index));
  return _mm_loadh_pd(_mm_load_sd(table + i0), table + i1);
}
template <>
inline void exp_parts<2>(Lanes<2> shifted, Lanes<2>& fraction, Lanes<2>& scale) {
  const __m128i k = _mm_sub_epi64(_mm_castpd_si128(shifted.v),
                                  _mm_set1_epi64x(std::int64_t(bits_of(kRoundingShift))));
  fraction = Lanes<2>(
      load_pair(kTables.exp2_fraction.data(), _mm_and_si128(k, _mm_set1_epi64x(kSteps - 1))));
  scale = Lanes<2>(_mm_castsi128_pd(
      _mm_slli_epi64(_mm_srli_epi64(_mm_add_epi64(k, _mm_set1_epi64x(kBiasSteps)), 6), 52)));
}
template <>
inline void log_parts<2>(Lanes<2> x, Lanes<2>& e, Lanes<2>& m, Lanes<2>& node, Lanes<2>& inverse,
                         Lanes<2>& log_node) {
  const __m128i b = _mm_castpd_si128(x.v);
  const __m128i mantissa = _mm_and_si128(b, _mm_set1_epi64x(0x000fffffffffffffLL));
  const __m128i i = _mm_srli_epi64(_mm_add_epi64(mantissa, _mm_set1_epi64x(1LL << 45)), 46);
  e = Lanes<2>(_mm_sub_pd(
      _mm_castsi128_pd(_mm_or_si128(_mm_srli_epi64(b, 52), _mm_set1_epi64x(0x4330000000000000LL))),
      _mm_set1_pd(4503599627371519.0)));
  m = Lanes<2>(_mm_castsi128_pd(_mm_or_si128(mantissa, _mm_set1_epi64x(0x3ff0000000000000LL))));
  node = Lanes<2>(load_pair(kTables.node.data(), i));
  inverse = Lanes<2>(load_pair(kTables.inverse_node.data(), i));
  log_node = Lanes<2>(load_pair(kTables.log_node.data(), i));
}
#endif
}  // namespace detail

/// e^x lane by lane for x in [-708, 709] (0 below it, e^709 above it; not for NaN). Relative
/// error within 4 units in the last place of std::exp.
template <int N>
[[gnu::always_inline]] inline Lanes<N> exp(Lanes<N> x) {
  using namespace detail;
  using L = Lanes<N>;
  const L low(-708.0), high(709.0);
  const L xc = select(x > high, high, select(x < low, low, x));
  // x = (64 e + j) ln 2 / 64 + r with |r| <= ln 2 / 128, so e^x = 2^e 2^(j / 64) e^r, and e^r
  // by its Taylor series to r^5 / 5!, whose remainder is below 4e-17 there.
  const L shifted = xc * L(kSteps / 0.69314718055994530942) + L(kRoundingShift);
  const L k = shifted - L(kRoundingShift);
  const L r = (xc - k * L(kLn2Hi / kSteps)) - k * L(kLn2Lo / kSteps);
  const L r2 = r * r;
  const L p = (L(1.0) + r) + r2 * (L(0.5) + r * L(1.0 / 6.0)) +
              (r2 * r2) * (L(1.0 / 24.0) + r * L(1.0 / 120.0));
  L fraction, scale;
  exp_parts(shifted, fraction, scale);
  return select(x < low, L(0.0), fraction * p * scale);
}

/// ln x lane by lane for a positive normal x (x >= 2.3e-308; 0 and subnormal x are taken as
/// 2.3e-308; not for NaN). Absolute error within 4 units in the last place of max(1, |ln x|).
template <int N>
[[gnu::always_inline]] inline Lanes<N> log(Lanes<N> x) {
  using namespace detail;
  using L = Lanes<N>;
  // x = 2^e m, m in [1, 2); t = 1 + i / 64 the node nearest m; ln x = e ln 2 + ln t + ln(1 + r)
  // with r = (m - t) / t, |r| <= 1 / 128 (m - t is exact), and ln(1 + r) by its series to
  // r^7 / 7, whose remainder is below 2e-18 there.
  const L smallest(kSmallestNormal);
  L el, m, node, inverse, log_node;
  log_parts(select(x < smallest, smallest, x), el, m, node, inverse, log_node);
  const L r = (m - node) * inverse;
  const L r2 = r * r;
  const L series =
      r + r2 * (L(-0.5) + r * L(1.0 / 3.0)) +
      (r2 * r2) * ((L(-0.25) + r * L(1.0 / 5.0)) + r2 * (L(-1.0 / 6.0) + r * L(1.0 / 7.0)));
  return (el * L(kLn2Hi) + log_node) + (series + el * L(kLn2Lo));
}

/// ln(1 + e^z) lane by lane, the softplus, for finite z: z itself where e^-z is below half a
/// unit in the last place of z.
template <int N>
[[gnu::always_inline]] inline Lanes<N> log1p_exp(Lanes<N> z) {
  const Lanes<N> cut(37.0);
  return select(z > cut, z, fast::log(Lanes<N>(1.0) + fast::exp(z)));
}

}  // namespace foresight::fast
