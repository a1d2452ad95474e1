#pragma once
/// \file The fields of a detection window (detector.hpp DetectionWindow), described once: their
/// names, units, types and values. Every writer of a window is made from this table: the CSV of
/// `foresight detect --out` (windows_csv), the JSON of `detect --json` and `--follow` (a field
/// of `json_key` at position json_row/json_col of its array), the Python module's arrays, and
/// the checks of a figures data file; a sweep's job results hold the fields of
/// sweep_window_fields().
#include <cstdint>
#include <string>
#include <vector>

#include "foresight/detect/detector.hpp"

namespace foresight {

/// How a field's value is held.
enum class WindowFieldType {
  integer,           ///< a signed count (the index)
  unsigned_integer,  ///< a 64-bit seed
  flag,              ///< true or false (1 or 0 in CSV)
  number,            ///< a double
  text,              ///< a string (text_value)
};

/// When a field has a value.
enum class WindowFieldDefined {
  always,
  scored,   ///< only for a scored window: blank in CSV, null in JSON, NaN in Python for a skipped
            ///< one (a flag, which has no blank in JSON or Python, is false there)
  skipped,  ///< only for a skipped window (JSON leaves the key out otherwise)
};

/// The writers a field appears in (bits of WindowField::writers).
inline constexpr unsigned kWindowCsv = 1u;
inline constexpr unsigned kWindowJson = 2u;
inline constexpr unsigned kWindowPython = 4u;

/// One field of a window.
struct WindowField {
  const char* name;  ///< the CSV column and the Python array
  const char* unit;  ///< SI unit ("m", "m2", "s", "rad"), "1" dimensionless, "" none
  WindowFieldType type;
  WindowFieldDefined defined;
  unsigned writers;  ///< kWindowCsv | kWindowJson | kWindowPython
  /// The JSON key holding it, and where in that key's array (json_row, json_col; -1: none):
  /// a scalar (-1, -1), an element of [x, y, theta] (-1, k), of a 2x2 matrix (r, c).
  const char* json_key;
  int json_row;
  int json_col;
  /// The range of a valid value (numbers): what a reader may check.
  double low;
  double high;
  /// The value of a number, flag (0 or 1) or integer field, as a double.
  double (*value)(const DetectionWindow&);
};

/// Every field of a window, in CSV column order (fields the CSV leaves out interleaved).
const std::vector<WindowField>& window_fields();

/// The field named `name` (its name, or for a JSON-only scalar its JSON key); throws
/// std::out_of_range when there is none.
const WindowField& window_field(const std::string& name);

/// The exact value of an unsigned_integer field (the seed), which a double cannot hold.
std::uint64_t unsigned_value(const WindowField& field, const DetectionWindow& window);
/// The value of a text field (the skip reason).
const std::string& text_value(const WindowField& field, const DetectionWindow& window);

/// The names of the fields of `writer` (kWindowCsv, kWindowPython), in order.
std::vector<std::string> window_columns(unsigned writer);

/// The windows as CSV: a header of window_columns(kWindowCsv), one row a window; numbers with
/// 17 significant digits, flags as 1 or 0, scored fields blank for a skipped window.
std::string windows_csv(const std::vector<DetectionWindow>& windows);

/// The column a swarm's windows (detect --swarm: the CSV, the text table) put before a window's
/// fields: the name of the robot's rigid body (text; a JSON window record of a swarm holds it
/// as the key `body`).
inline constexpr const char* kBodyColumn = "body";

/// A swarm's windows as CSV: a header of kBodyColumn then window_columns(kWindowCsv), one row a
/// window of a robot (its body's name, then the cells of windows_csv), window by window index,
/// the robots in order within each.
std::string swarm_windows_csv(const SwarmDetectionRun& run);

/// One field of a sweep's job result (a window reduced to what merge_sweep reads).
struct SweepWindowField {
  const char* key;     ///< the result's JSON key
  const char* window;  ///< the window_fields() field it holds
};

/// The fields of a window in a sweep's job result, in order (t0_s, t1_s, skipped, then the
/// scored ones, which a skipped window leaves out); the fault flag is `flag` there.
const std::vector<SweepWindowField>& sweep_window_fields();

/// The key of window field `window_field` in a sweep's job result; throws std::out_of_range
/// when the result does not hold it.
const char* sweep_window_key(const std::string& window_field);

/// The rule that flags a window, in words, for a text report: "fault flag: the surprise
/// -log10(p-value) >= 2.556 (p-value <= 0.00278)" (the score, its threshold in its unit).
std::string fault_rule_text(const DetectorSettings& settings);

}  // namespace foresight
