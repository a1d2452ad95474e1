#include "foresight/core/error.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace foresight {

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

namespace {
bool is_control(char c) {
  const auto b = static_cast<unsigned char>(c);
  return b < 0x20 || b == 0x7f;
}
}  // namespace

bool has_control_character(const std::string& text) {
  return std::any_of(text.begin(), text.end(), is_control);
}

std::string printable_text(const std::string& text) {
  if (!has_control_character(text)) return text;
  std::string out;
  for (const char c : text) {
    if (!is_control(c)) {
      out += c;
      continue;
    }
    char escaped[5];
    std::snprintf(escaped, sizeof escaped, "\\x%02x", static_cast<unsigned char>(c));
    out += escaped;
  }
  return out;
}

}  // namespace foresight
