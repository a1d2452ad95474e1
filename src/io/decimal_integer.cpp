#include "io/decimal_integer.hpp"

#include <charconv>
#include <optional>

namespace foresight::io {
namespace {

// The magnitude of `text`'s digits, if it is one or more decimal digits and fits in 64 bits.
std::optional<std::uint64_t> decimal_digits(const std::string& text, std::size_t from) {
  if (from >= text.size()) return std::nullopt;
  for (std::size_t k = from; k < text.size(); ++k)
    if (text[k] < '0' || text[k] > '9') return std::nullopt;
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data() + from, text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return v;
}

}  // namespace

bool parse_decimal_integer(const std::string& text, std::int64_t lo, std::uint64_t hi,
                           std::int64_t& value) {
  const bool negative = !text.empty() && text[0] == '-';
  const std::optional<std::uint64_t> magnitude = decimal_digits(text, negative ? 1 : 0);
  if (!magnitude) return false;
  if (negative) {
    // -magnitude >= lo, computed without overflow: lo < 0 and magnitude <= -lo.
    if (lo >= 0 || *magnitude > std::uint64_t(-(lo + 1)) + 1u) return false;
    value = *magnitude == 0 ? 0 : -std::int64_t(*magnitude - 1u) - 1;
    return true;
  }
  if (*magnitude > hi || (lo > 0 && *magnitude < std::uint64_t(lo))) return false;
  value = std::int64_t(*magnitude);  // callers with hi beyond INT64_MAX use the magnitude
  return true;
}

}  // namespace foresight::io
