#pragma once
// Strict decimal integers, as the command line's integer flags, a sweep's job indices and the
// like are written. Internal to the library.
#include <cstdint>
#include <string>

namespace foresight::io {

/// Whether `text` is a decimal integer in [lo, hi] and nothing else: digits, with a leading '-'
/// only for a negative value; no '+', spaces, hexadecimal or octal prefix, exponent or
/// fraction. Sets `value` (for hi beyond INT64_MAX only the check is meaningful).
bool parse_decimal_integer(const std::string& text, std::int64_t lo, std::uint64_t hi,
                           std::int64_t& value);

}  // namespace foresight::io
