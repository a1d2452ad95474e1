// The fields of a detection window (see detect/window_fields.hpp).
#include "detect/window_fields.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace foresight {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr unsigned kAll = kWindowCsv | kWindowJson | kWindowPython;
constexpr unsigned kJsonPython = kWindowJson | kWindowPython;
using T = WindowFieldType;
using D = WindowFieldDefined;
using W = DetectionWindow;

/// A scored number of every writer, a scalar of JSON under its own name.
WindowField scored(const char* name, const char* unit, double low, double high,
                   double (*value)(const W&)) {
  return {name, unit, T::number, D::scored, kAll, name, -1, -1, low, high, value};
}

std::vector<WindowField> make_fields() {
  // clang-format off
  return {
      {"index", "", T::integer, D::always, kAll, "index", -1, -1, 0, kInf,
       [](const W& w) { return double(w.index); }},
      {"seed", "", T::unsigned_integer, D::always, kJsonPython, "seed", -1, -1, 0, kInf,
       [](const W& w) { return double(w.seed); }},
      {"t0_s", "s", T::number, D::always, kAll, "t0_s", -1, -1, -kInf, kInf,
       [](const W& w) { return w.t0_s; }},
      {"t1_s", "s", T::number, D::always, kAll, "t1_s", -1, -1, -kInf, kInf,
       [](const W& w) { return w.t1_s; }},
      {"skipped", "", T::flag, D::always, kAll, "skipped", -1, -1, 0, 1,
       [](const W& w) { return w.skipped ? 1.0 : 0.0; }},
      {"skip_reason", "", T::text, D::skipped, kJsonPython, "skip_reason", -1, -1, 0, 0, nullptr},
      {"start_x_m", "m", T::number, D::scored, kAll, "start", -1, 0, -kInf, kInf,
       [](const W& w) { return w.start.x_m; }},
      {"start_y_m", "m", T::number, D::scored, kAll, "start", -1, 1, -kInf, kInf,
       [](const W& w) { return w.start.y_m; }},
      {"start_theta_rad", "rad", T::number, D::scored, kAll, "start", -1, 2, -kInf, kInf,
       [](const W& w) { return w.start.theta_rad; }},
      {"predicted_x_m", "m", T::number, D::scored, kAll, "predicted_mean_m", -1, 0, -kInf, kInf,
       [](const W& w) { return w.predicted_mean_m[0]; }},
      {"predicted_y_m", "m", T::number, D::scored, kAll, "predicted_mean_m", -1, 1, -kInf, kInf,
       [](const W& w) { return w.predicted_mean_m[1]; }},
      {"predicted_median_x_m", "m", T::number, D::scored, kWindowJson, "predicted_median_m", -1, 0,
       -kInf, kInf, [](const W& w) { return w.predicted_median_m[0]; }},
      {"predicted_median_y_m", "m", T::number, D::scored, kWindowJson, "predicted_median_m", -1, 1,
       -kInf, kInf, [](const W& w) { return w.predicted_median_m[1]; }},
      {"cov_xx_m2", "m2", T::number, D::scored, kAll, "predicted_cov_m2", 0, 0, 0, kInf,
       [](const W& w) { return w.predicted_cov_m2[0][0]; }},
      {"cov_xy_m2", "m2", T::number, D::scored, kAll, "predicted_cov_m2", 0, 1, -kInf, kInf,
       [](const W& w) { return w.predicted_cov_m2[0][1]; }},
      {"cov_yx_m2", "m2", T::number, D::scored, kWindowJson, "predicted_cov_m2", 1, 0, -kInf, kInf,
       [](const W& w) { return w.predicted_cov_m2[1][0]; }},
      {"cov_yy_m2", "m2", T::number, D::scored, kAll, "predicted_cov_m2", 1, 1, 0, kInf,
       [](const W& w) { return w.predicted_cov_m2[1][1]; }},
      {"observed_x_m", "m", T::number, D::scored, kAll, "observed_m", -1, 0, -kInf, kInf,
       [](const W& w) { return w.observed.x_m; }},
      {"observed_y_m", "m", T::number, D::scored, kAll, "observed_m", -1, 1, -kInf, kInf,
       [](const W& w) { return w.observed.y_m; }},
      {"observed_theta_rad", "rad", T::number, D::scored, kWindowJson, "observed_theta_rad", -1,
       -1, -kInf, kInf, [](const W& w) { return w.observed.theta_rad; }},
      scored("distance_m", "m", 0, kInf, [](const W& w) { return w.distance_m; }),
      scored("smoothed_m", "m", 0, kInf, [](const W& w) { return w.smoothed_m; }),
      scored("mahalanobis", "1", 0, kInf, [](const W& w) { return w.mahalanobis; }),
      scored("p_value", "1", 0, 1, [](const W& w) { return w.p_value; }),
      scored("surprise", "1", 0, kInf, [](const W& w) { return w.surprise; }),
      scored("log_score", "1", -kInf, kInf, [](const W& w) { return w.log_score; }),
      scored("energy_score_m", "m", 0, kInf, [](const W& w) { return w.energy_score_m; }),
      scored("score", "1", 0, kInf, [](const W& w) { return w.score; }),
      {"fault", "", T::flag, D::scored, kAll, "fault", -1, -1, 0, 1,
       [](const W& w) { return w.fault ? 1.0 : 0.0; }},
  };
  // clang-format on
}

}  // namespace

const std::vector<WindowField>& window_fields() {
  static const std::vector<WindowField> fields = make_fields();
  return fields;
}

const WindowField& window_field(const std::string& name) {
  for (const WindowField& f : window_fields())
    if (name == f.name || (f.json_row < 0 && f.json_col < 0 && name == f.json_key)) return f;
  throw std::out_of_range("no window field '" + name + "'");
}

std::uint64_t unsigned_value(const WindowField& field, const DetectionWindow& window) {
  if (std::string(field.name) == "seed") return window.seed;
  return static_cast<std::uint64_t>(field.value(window));
}

const std::string& text_value(const WindowField& /*field*/, const DetectionWindow& window) {
  return window.skip_reason;  // the one text field
}

std::vector<std::string> window_columns(unsigned writer) {
  std::vector<std::string> names;
  for (const WindowField& f : window_fields())
    if ((f.writers & writer) != 0) names.emplace_back(f.name);
  return names;
}

namespace {

/// The CSV header: `first` (a column before the window's, when not null) and the window columns.
void write_csv_header(std::ostringstream& s, const char* first) {
  const char* comma = "";
  if (first != nullptr) {
    s << first;
    comma = ",";
  }
  for (const std::string& name : window_columns(kWindowCsv)) {
    s << comma << name;
    comma = ",";
  }
  s << "\n";
}

/// One window's CSV row, after `first` (a cell before the window's, when not null).
void write_csv_row(std::ostringstream& s, const DetectionWindow& w, const std::string* first) {
  const char* comma = "";
  if (first != nullptr) {
    s << *first;
    comma = ",";
  }
  for (const WindowField& f : window_fields()) {
    if ((f.writers & kWindowCsv) == 0) continue;
    s << comma;
    comma = ",";
    if (w.skipped && f.defined == WindowFieldDefined::scored) continue;
    switch (f.type) {
      case WindowFieldType::integer:
        s << static_cast<std::int64_t>(f.value(w));
        break;
      case WindowFieldType::unsigned_integer:
        s << unsigned_value(f, w);
        break;
      case WindowFieldType::flag:
        s << (f.value(w) != 0.0 ? 1 : 0);
        break;
      case WindowFieldType::number:
        s << f.value(w);
        break;
      case WindowFieldType::text:
        s << text_value(f, w);
        break;
    }
  }
  s << "\n";
}

}  // namespace

std::string windows_csv(const std::vector<DetectionWindow>& windows) {
  std::ostringstream s;
  s.precision(17);
  write_csv_header(s, nullptr);
  for (const DetectionWindow& w : windows) write_csv_row(s, w, nullptr);
  return s.str();
}

std::string swarm_windows_csv(const SwarmDetectionRun& run) {
  std::ostringstream s;
  s.precision(17);
  write_csv_header(s, kBodyColumn);
  std::size_t most = 0;
  for (const DetectionRun& r : run.robots) most = std::max(most, r.windows.size());
  for (std::size_t i = 0; i < most; ++i)
    for (std::size_t j = 0; j < run.robots.size(); ++j)
      if (i < run.robots[j].windows.size())
        write_csv_row(s, run.robots[j].windows[i], &run.bodies[j]);
  return s.str();
}

const std::vector<SweepWindowField>& sweep_window_fields() {
  static const std::vector<SweepWindowField> fields = {{"t0_s", "t0_s"},
                                                       {"t1_s", "t1_s"},
                                                       {"skipped", "skipped"},
                                                       {"score", "score"},
                                                       {"p_value", "p_value"},
                                                       {"distance_m", "distance_m"},
                                                       {"mahalanobis", "mahalanobis"},
                                                       {"flag", "fault"}};
  return fields;
}

const char* sweep_window_key(const std::string& window_field) {
  for (const SweepWindowField& f : sweep_window_fields())
    if (window_field == f.window) return f.key;
  throw std::out_of_range("a sweep result holds no window field '" + window_field + "'");
}

std::string fault_rule_text(const DetectorSettings& s) {
  const std::string what =
      s.score == DetectionScore::distance ? "the distance to the predicted mean"
      : s.score == DetectionScore::smoothed
          ? "the distance averaged over the last " + std::to_string(s.smooth_windows) + " windows"
      : s.score == DetectionScore::mahalanobis ? "the Mahalanobis distance"
                                               : "the surprise -log10(p-value)";
  char rule[160];
  std::snprintf(rule, sizeof rule, "fault flag: %s >= %.4g%s", what.c_str(), s.threshold,
                score_in_metres(s.score) ? " m" : "");
  std::string text = rule;
  if (s.score == DetectionScore::surprise) {
    std::snprintf(rule, sizeof rule, " (p-value <= %.3g)", std::pow(10.0, -s.threshold));
    text += rule;
  }
  return text;
}

}  // namespace foresight
