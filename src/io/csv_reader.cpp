#include "io/csv_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <utility>

#include "foresight/core/error.hpp"

namespace foresight::io {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

}  // namespace

std::string trimmed(std::string_view text) {
  const std::size_t begin = text.find_first_not_of(" \t\r");
  if (begin == std::string_view::npos) return "";
  return std::string(text.substr(begin, text.find_last_not_of(" \t\r") - begin + 1));
}

bool is_blank_line(const std::vector<std::string>& fields) {
  return fields.size() == 1 && trimmed(fields[0]).empty();
}

std::string joined(const std::vector<std::string>& fields) {
  std::string s;
  for (std::size_t i = 0; i < fields.size(); ++i) s += (i ? "," : "") + fields[i];
  return s;
}

bool parse_finite(std::string_view text, double& value) {
  text = trim(text);
  if (text.empty()) return false;
  if (text.front() == '+') text.remove_prefix(1);
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end && std::isfinite(value);
}

void split_csv_line(std::string_view line, std::vector<std::string>& fields) {
  fields.clear();
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field.push_back('"');
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field.push_back(c);
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(std::move(field));
      field.clear();
    } else {
      field.push_back(c);
    }
  }
  fields.push_back(std::move(field));
}

CsvReader::CsvReader(const std::string& path, std::optional<FollowInput> follow)
    : in_(path, follow) {}

bool CsvReader::next(std::vector<std::string>& fields) {
  if (!in_.read_line(buffer_)) {
    if (in_.was_empty()) throw InputError::in_file(path(), "file is empty");
    return false;
  }
  if (buffer_.find('\0') != std::string::npos)
    throw InputError::at_line(path(), line(), "binary data (NUL byte) where text was expected");
  split_csv_line(buffer_, fields);
  return true;
}

void CsvReader::require_final_line_break() const {
  if (in_.was_empty() || in_.ended_with_line_break()) return;
  throw InputError::at_line(path(), line(),
                            "last row has no line break at its end: the file looks truncated");
}

double CsvReader::number(const std::string& field, const std::string& what) const {
  double v = 0.0;
  if (!parse_finite(field, v))
    throw InputError::at_line(path(), line(), what + " is not a finite number: '" + field + "'");
  return v;
}

long CsvReader::integer(const std::string& field, const std::string& what) const {
  const std::string_view t = trim(field);
  long v = 0;
  const char* end = t.data() + t.size();
  auto [ptr, ec] = std::from_chars(t.data(), end, v);
  if (t.empty() || ec != std::errc() || ptr != end)
    throw InputError::at_line(path(), line(), what + " is not an integer: '" + field + "'");
  return v;
}

}  // namespace foresight::io
