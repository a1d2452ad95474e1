#pragma once
/// \file A stable 64-bit hash of bytes (FNV-1a): names of cache entries and sweep jobs, the same
/// on every machine and run. Not for security.
#include <cstdint>
#include <string>
#include <string_view>

namespace foresight {

/// FNV-1a of `bytes`, continuing from `h` (the standard offset basis by default).
inline std::uint64_t fnv1a(std::string_view bytes, std::uint64_t h = 1469598103934665603ULL) {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

/// `h` as 16 lower-case hex digits.
inline std::string hex16(std::uint64_t h) {
  constexpr char kDigits[] = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) s[static_cast<std::size_t>(i)] = kDigits[h & 15U];
  return s;
}

}  // namespace foresight
