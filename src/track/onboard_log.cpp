// The robot's on-board log (see foresight/track/onboard_log.hpp).
#include "foresight/track/onboard_log.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "foresight/core/error.hpp"
#include "io/csv_reader.hpp"

namespace foresight {
namespace {

constexpr std::size_t kLogFields = 1 + kIrSensorCount + 2;

std::vector<std::string> expected_header() {
  std::vector<std::string> names{"time_s"};
  for (int i = 0; i < kIrSensorCount; ++i) names.push_back("ir" + std::to_string(i));
  names.push_back("left_steps_s");
  names.push_back("right_steps_s");
  return names;
}

/// Parses an integer field and checks it lies in [lo, hi].
int bounded_integer(const io::CsvReader& in, const std::string& field, const std::string& what,
                    long lo, long hi) {
  const long v = in.integer(field, what);
  if (v < lo || v > hi) {
    throw InputError::at_line(in.path(), in.line(),
                              what + " " + std::to_string(v) + " is outside " + std::to_string(lo) +
                                  ".." + std::to_string(hi));
  }
  return static_cast<int>(v);
}

void read_row(const io::CsvReader& in, const std::vector<std::string>& f,
              const std::vector<std::string>& names, OnboardLog& log) {
  if (f.size() != kLogFields) {
    throw InputError::at_line(
        in.path(), in.line(),
        "row has " + std::to_string(f.size()) + " fields, expected " + std::to_string(kLogFields));
  }
  const double t_s = in.number(f[0], "time_s");
  if (!log.t_s.empty() && !(t_s > log.t_s.back())) {
    throw InputError::at_line(in.path(), in.line(),
                              "time_s " + f[0] + " does not increase (previous row at " +
                                  std::to_string(log.t_s.back()) + " s)");
  }
  std::array<int, kIrSensorCount> ir{};
  for (std::size_t i = 0; i < ir.size(); ++i)
    ir[i] = bounded_integer(in, f[1 + i], names[1 + i], 0, kIrMaxReading);
  const int left = bounded_integer(in, f[kLogFields - 2], names[kLogFields - 2],
                                   -kMaxWheelCommandStepsS, kMaxWheelCommandStepsS);
  const int right = bounded_integer(in, f[kLogFields - 1], names[kLogFields - 1],
                                    -kMaxWheelCommandStepsS, kMaxWheelCommandStepsS);
  log.t_s.push_back(t_s);
  log.ir.push_back(ir);
  log.left_steps_s.push_back(left);
  log.right_steps_s.push_back(right);
}

}  // namespace

OnboardLog read_onboard_log(const std::string& path) {
  io::CsvReader in(path);
  const std::vector<std::string> names = expected_header();
  std::vector<std::string> fields;
  if (!in.next(fields)) throw InputError::in_file(path, "file is empty");
  if (fields != names) {
    throw InputError::at_line(
        path, in.line(),
        "header is '" + io::joined(fields) + "', expected '" + io::joined(names) + "'");
  }
  OnboardLog log;
  log.source_file = path;
  while (in.next(fields))
    if (!io::is_blank_line(fields)) read_row(in, fields, names, log);
  if (log.size() == 0) throw InputError::at_line(path, in.line(), "no data rows after the header");
  in.require_final_line_break();
  return log;
}

std::string format_onboard_log(const OnboardLog& log) {
  const std::size_t n = log.size();
  if (log.ir.size() != n || log.left_steps_s.size() != n || log.right_steps_s.size() != n)
    throw InputError("on-board log: its columns differ in length");
  if (n == 0) throw InputError("on-board log: no rows");
  std::string text = io::joined(expected_header()) + "\n";
  char row[160];
  for (std::size_t k = 0; k < n; ++k) {
    const bool increases =
        k == 0 || std::round(log.t_s[k] * 1000.0) > std::round(log.t_s[k - 1] * 1000.0);
    if (!std::isfinite(log.t_s[k]) || !increases)
      throw InputError("on-board log: time_s must be finite and increase by at least 1 ms, row " +
                       std::to_string(k));
    for (const int r : log.ir[k])
      if (r < 0 || r > kIrMaxReading)
        throw InputError("on-board log: reading " + std::to_string(r) + " outside 0..4095, row " +
                         std::to_string(k));
    for (const int c : {log.left_steps_s[k], log.right_steps_s[k]})
      if (c < -kMaxWheelCommandStepsS || c > kMaxWheelCommandStepsS)
        throw InputError("on-board log: command " + std::to_string(c) +
                         " outside -1000..1000, row " + std::to_string(k));
    const auto& ir = log.ir[k];
    std::snprintf(row, sizeof row, "%.3f,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d\n", log.t_s[k], ir[0], ir[1],
                  ir[2], ir[3], ir[4], ir[5], ir[6], ir[7], log.left_steps_s[k],
                  log.right_steps_s[k]);
    text += row;
  }
  return text;
}

}  // namespace foresight
