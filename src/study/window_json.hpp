#pragma once
// A detection window as JSON, made from its field table (detect/window_fields.hpp):
// what `detect --json`, `detect --follow` and a sweep's job results write. Header-only, for the
// files that write JSON (nlohmann_json stays out of the public headers and below study/).
#include <nlohmann/json.hpp>

#include "detect/window_fields.hpp"

namespace foresight {

/// The value of `field` for `w` as JSON: a number, integer or boolean.
inline nlohmann::json window_field_json(const WindowField& field, const DetectionWindow& w) {
  switch (field.type) {
    case WindowFieldType::integer:
      return static_cast<std::int64_t>(field.value(w));
    case WindowFieldType::unsigned_integer:
      return unsigned_value(field, w);
    case WindowFieldType::flag:
      return field.value(w) != 0.0;
    case WindowFieldType::number:
      return field.value(w);
    case WindowFieldType::text:
      return text_value(field, w);
  }
  return nullptr;
}

/// The JSON object of window `w`: every field with kWindowJson at its key (and place in the
/// key's array); a scored field null (its whole key) for a skipped window, a flag false; a
/// skipped-only field only for a skipped window.
inline nlohmann::json window_record_json(const DetectionWindow& w) {
  nlohmann::json j = nlohmann::json::object();
  for (const WindowField& f : window_fields()) {
    if ((f.writers & kWindowJson) == 0) continue;
    const bool blank = w.skipped && f.defined == WindowFieldDefined::scored;
    if (!w.skipped && f.defined == WindowFieldDefined::skipped) continue;
    if (blank && f.type != WindowFieldType::flag) {
      j[f.json_key] = nullptr;
    } else if (f.json_row >= 0) {
      j[f.json_key][f.json_row][f.json_col] = window_field_json(f, w);
    } else if (f.json_col >= 0) {
      j[f.json_key][f.json_col] = window_field_json(f, w);
    } else {
      j[f.json_key] = window_field_json(f, w);
    }
  }
  return j;
}

/// The window as a sweep's job result holds it (sweep_window_fields): its scored fields left
/// out when it was skipped.
inline nlohmann::json sweep_window_json(const DetectionWindow& w) {
  nlohmann::json j = nlohmann::json::object();
  for (const SweepWindowField& s : sweep_window_fields()) {
    const WindowField& f = window_field(s.window);
    if (w.skipped && f.defined == WindowFieldDefined::scored) continue;
    j[s.key] = window_field_json(f, w);
  }
  return j;
}

}  // namespace foresight
