#include "study/figure_data.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>

#include "detect/window_fields.hpp"
#include "foresight/core/error.hpp"
#include "io/input_file.hpp"

namespace foresight {
namespace {
namespace figure_data_check {

using json = nlohmann::json;

// Magnitudes a figure can draw: beyond them matplotlib's limits and Python's float arithmetic
// (x ** 2 overflows past 1e154) fail, and no verb writes them.
constexpr double kCoordinateM = 1e4;  ///< positions, radii, thresholds in metres
constexpr double kVarianceM2 = 1e8;   ///< covariance entries
constexpr double kTimeS = 1e9;        ///< times and periods
constexpr double kValue = 1e12;       ///< scores, counts, other numbers

/// Where a value sits in the data (`windows[3].endpoints_m[7]`), spelled out only for a message.
struct Where {
  const Where* parent = nullptr;
  const char* key = nullptr;  ///< a member's name; nullptr for an array element
  std::size_t index = 0;

  Where operator[](const char* member) const { return {this, member, 0}; }
  Where operator[](std::size_t element) const { return {this, nullptr, element}; }

  std::string text() const {
    std::vector<const Where*> chain;
    for (const Where* w = this; w->parent != nullptr; w = w->parent) chain.push_back(w);
    std::string s;
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      if ((*it)->key == nullptr) {
        s += "[" + std::to_string((*it)->index) + "]";
      } else {
        s += (s.empty() ? "" : ".") + std::string((*it)->key);
      }
    }
    return s.empty() ? "(top level)" : s;
  }
};

const char* type_name(const json& v) {
  return v.is_null()      ? "null"
         : v.is_boolean() ? "a boolean"
         : v.is_number()  ? "a number"
         : v.is_string()  ? "a string"
         : v.is_array()   ? "an array"
                          : "an object";
}

/// The checks of one data file; every refusal names the file and the key.
class Check {
 public:
  explicit Check(const std::string& file) : file_(file) {}

  [[noreturn]] void fail(const Where& w, const std::string& what) const {
    throw InputError::in_file(file_, "'" + w.text() + "' " + what);
  }

  /// The member `w.key` of `object` (an object), which must be present.
  const json& field(const json& object, const Where& w) const {
    const auto it = object.find(w.key);
    if (it == object.end()) fail(w, "is missing");
    return *it;
  }
  /// Whether `object` has the member `key` and it is not null.
  static bool given(const json& object, const char* key) {
    const auto it = object.find(key);
    return it != object.end() && !it->is_null();
  }

  const json& object(const json& v, const Where& w) const {
    if (!v.is_object()) fail(w, std::string("must be an object, not ") + type_name(v));
    return v;
  }
  const json& array(const json& v, const Where& w, std::size_t min, std::size_t max) const {
    if (!v.is_array()) fail(w, std::string("must be an array, not ") + type_name(v));
    if (v.size() < min || v.size() > max) {
      fail(w, "must hold " +
                  (min == max ? std::to_string(min)
                              : std::to_string(min) + " to " + std::to_string(max)) +
                  " elements, not " + std::to_string(v.size()));
    }
    return v;
  }
  double number(const json& v, const Where& w, double lo, double hi) const {
    if (!v.is_number()) fail(w, std::string("must be a number, not ") + type_name(v));
    const double x = v.get<double>();
    if (!(std::isfinite(x) && x >= lo && x <= hi)) {
      fail(w, "must be a finite number in [" + number_text(lo) + ", " + number_text(hi) +
                  "], not " + number_text(x));
    }
    return x;
  }
  /// A number, or null (an unobserved or undefined value).
  void number_or_null(const json& v, const Where& w, double lo, double hi) const {
    if (!v.is_null()) number(v, w, lo, hi);
  }
  std::size_t index(const json& v, const Where& w, std::size_t size) const {
    if (!v.is_number_integer() || v.get<long long>() < 0 ||
        static_cast<unsigned long long>(v.get<long long>()) >= size) {
      fail(w, "must be an index below " + std::to_string(size));
    }
    return static_cast<std::size_t>(v.get<long long>());
  }
  void boolean(const json& v, const Where& w) const {
    if (!v.is_boolean()) fail(w, std::string("must be true or false, not ") + type_name(v));
  }
  void text(const json& v, const Where& w) const {
    if (!v.is_string()) fail(w, std::string("must be a string, not ") + type_name(v));
    if (v.get_ref<const std::string&>().size() > kMaxFigureTextBytes)
      fail(w, "is longer than " + std::to_string(kMaxFigureTextBytes) + " bytes");
  }

  // Members, by kind.
  double number_at(const json& o, const Where& w, double lo, double hi) const {
    return number(field(o, w), w, lo, hi);
  }
  void optional_number_at(const json& o, const Where& w, double lo, double hi) const {
    if (given(o, w.key)) number_at(o, w, lo, hi);
  }
  void text_at(const json& o, const Where& w) const { text(field(o, w), w); }
  void boolean_at(const json& o, const Where& w) const { boolean(field(o, w), w); }
  const json& object_at(const json& o, const Where& w) const { return object(field(o, w), w); }
  const json& array_at(const json& o, const Where& w, std::size_t min, std::size_t max) const {
    return array(field(o, w), w, min, max);
  }

  /// Calls f(element, where) for each element of the array member `w.key` of `o` (min to max of
  /// them), which must be an object.
  template <class F>
  void each_object_at(const json& o, const Where& w, std::size_t min, std::size_t max, F f) const {
    const json& a = array_at(o, w, min, max);
    for (std::size_t i = 0; i < a.size(); ++i) {
      const Where at = w[i];
      f(object(a[i], at), at);
    }
  }

  /// A point [x, y] (and up to `extra` more numbers) in metres.
  void point(const json& v, const Where& w, std::size_t extra = 0) const {
    array(v, w, 2, 2 + extra);
    for (std::size_t i = 0; i < v.size(); ++i) number(v[i], w[i], -kCoordinateM, kCoordinateM);
  }
  /// An array of at most `max` points.
  void points(const json& v, const Where& w, std::size_t min, std::size_t max) const {
    array(v, w, min, max);
    for (std::size_t i = 0; i < v.size(); ++i) point(v[i], w[i]);
  }
  /// A 2x2 covariance in m^2: a drawable ellipse needs non-negative variances.
  void covariance(const json& v, const Where& w) const {
    array(v, w, 2, 2);
    for (std::size_t r = 0; r < 2; ++r) {
      array(v[r], w[r], 2, 2);
      for (std::size_t c = 0; c < 2; ++c)
        number(v[r][c], w[r][c], r == c ? 0.0 : -kVarianceM2, kVarianceM2);
    }
  }

  /// What every kind but roc draws its circle and ellipse with.
  void figure_context(const json& d, const Where& top) const {
    const Where w = top["figure"];
    const json& f = object_at(d, w);
    number_at(f, w["arena_radius_m"], 1e-6, kCoordinateM);
    number_at(f, w["circle_threshold_m"], 0.0, kCoordinateM);
    number_at(f, w["ellipse_threshold"], 0.0, kValue);
  }
  /// The score and threshold, and the settings shown in titles.
  void scoring(const json& d, const Where& top) const {
    const Where score = top["score_name"];
    text_at(d, score);
    const std::string& name = field(d, score).get_ref<const std::string&>();
    if (name != "distance" && name != "smoothed" && name != "mahalanobis" && name != "surprise")
      fail(score, "must be distance, smoothed, mahalanobis or surprise");
    number_at(d, top["threshold"], 0.0, kValue);
    number_at(d, top["position_noise_m"], 0.0, kCoordinateM);
    text_at(d, top["fidelity"]);
    number_at(d, top["samples"], 0.0, kValue);
  }

 private:
  std::string file_;
};

/// The scalar window field `name` of window `x` (at `w`), checked by its type and range in the
/// window field table, within what a figure can draw.
void window_scalar(const Check& c, const json& x, const Where& w, const char* name) {
  const WindowField& f = window_field(name);
  if (f.type == WindowFieldType::flag) {
    c.boolean_at(x, w[f.json_key]);
    return;
  }
  const double drawable = std::string(f.unit) == "s" ? kTimeS : kValue;
  c.number_at(x, w[f.json_key], std::max(f.low, -drawable), std::min(f.high, drawable));
}

/// An observed path [[t_s, x_m, y_m]...], the member `w.key` of `o`.
void observed_path(const Check& c, const json& o, const Where& w) {
  const json& p = c.array_at(o, w, 0, kMaxFigurePathPoints);
  for (std::size_t i = 0; i < p.size(); ++i) {
    c.array(p[i], w[i], 3, 3);
    c.number(p[i][0], w[i][std::size_t{0}], -kTimeS, kTimeS);
    for (std::size_t k = 1; k < 3; ++k) c.number(p[i][k], w[i][k], -kCoordinateM, kCoordinateM);
  }
}

/// The settings that every detection figure shows.
void detection_settings(const Check& c, const json& d, const Where& top) {
  c.figure_context(d, top);
  c.scoring(d, top);
  c.text_at(d, top["tracking"]);
  c.number_at(d, top["period_s"], 0.0, kTimeS);
  c.number_at(d, top["smooth_windows"], 0.0, kValue);
  c.optional_number_at(d, top["onset_s"], -kTimeS, kTimeS);
}

void check_detect(const Check& c, const json& d) {
  const Where top;
  detection_settings(c, d, top);
  c.optional_number_at(d, top["first_alarm_s"], -kTimeS, kTimeS);
  observed_path(c, d, top["observed_path"]);
  const Where windows = top["windows"];
  const json& ws = c.array_at(d, windows, 1, kMaxFigureWindows);
  for (std::size_t k = 0; k < ws.size(); ++k) {
    const Where w = windows[k];
    const json& x = c.object(ws[k], w);
    for (const char* name : {"skipped", "t0_s", "t1_s"}) window_scalar(c, x, w, name);
    if (x["skipped"].get<bool>()) {
      if (Check::given(x, "skip_reason")) c.text_at(x, w["skip_reason"]);
      continue;
    }
    if (Check::given(x, "rollout_paths_m")) {
      const Where rp = w["rollout_paths_m"];
      const json& paths = c.array_at(x, rp, 0, kMaxFigureRolloutPaths);
      for (std::size_t i = 0; i < paths.size(); ++i)
        c.points(paths[i], rp[i], 0, kMaxFigurePathPoints);
    }
    c.points(c.field(x, w["predicted_path_m"]), w["predicted_path_m"], 0, kMaxFigurePathPoints);
    c.point(c.field(x, w["start"]), w["start"], 1);
    c.points(c.field(x, w["endpoints_m"]), w["endpoints_m"], 0, kMaxFigureCloudPoints);
    c.point(c.field(x, w["observed_m"]), w["observed_m"]);
    c.point(c.field(x, w["predicted_mean_m"]), w["predicted_mean_m"]);
    if (Check::given(x, "predicted_median_m"))
      c.point(x["predicted_median_m"], w["predicted_median_m"]);
    c.covariance(c.field(x, w["predicted_cov_m2"]), w["predicted_cov_m2"]);
    for (const char* name :
         {"fault", "distance_m", "smoothed_m", "mahalanobis", "p_value", "surprise"})
      window_scalar(c, x, w, name);
  }
}

void check_detect_swarm(const Check& c, const json& d) {
  const Where top;
  detection_settings(c, d, top);
  c.text_at(d, top["neighbours"]);
  c.each_object_at(d, top["bodies"], 1, kMaxFigureRuns, [&](const json& b, const Where& bw) {
    c.text_at(b, bw["body"]);
    c.boolean_at(b, bw["flagged"]);
    c.optional_number_at(b, bw["first_alarm_s"], -kTimeS, kTimeS);
    observed_path(c, b, bw["observed_path"]);
    c.each_object_at(b, bw["windows"], 0, kMaxFigureWindows, [&](const json& x, const Where& w) {
      for (const char* name : {"skipped", "t0_s", "t1_s"}) window_scalar(c, x, w, name);
      if (x["skipped"].get<bool>()) return;
      for (const char* name : {"fault", "distance_m", "mahalanobis", "p_value", "surprise"})
        window_scalar(c, x, w, name);
      if (!Check::given(x, "endpoints_m")) return;
      c.points(x["endpoints_m"], w["endpoints_m"], 0, kMaxFigureCloudPoints);
      c.point(c.field(x, w["observed_m"]), w["observed_m"]);
      c.point(c.field(x, w["predicted_mean_m"]), w["predicted_mean_m"]);
      c.covariance(c.field(x, w["predicted_cov_m2"]), w["predicted_cov_m2"]);
    });
  });
}

void check_repeats(const Check& c, const json& d) {
  const Where top;
  c.figure_context(d, top);
  c.scoring(d, top);
  c.number_at(d, top["horizon_s"], 0.0, kTimeS);
  const Where start = top["nominal_start"];
  const json& s = c.array_at(d, start, 3, 3);
  c.number(s[0], start[std::size_t{0}], -kCoordinateM, kCoordinateM);
  c.number(s[1], start[1], -kCoordinateM, kCoordinateM);
  c.number(s[2], start[2], -kValue, kValue);
  const Where times = top["times_s"];
  const json& t = c.array_at(d, times, 1, kMaxFigureTimes);
  for (std::size_t k = 0; k < t.size(); ++k) c.number(t[k], times[k], -kTimeS, kTimeS);
  const std::size_t n = t.size();
  for (const char* key : {"healthy_observed", "faulty_observed"}) {
    const Where w = top[key];
    const json& counts = c.array_at(d, w, 0, n);
    for (std::size_t k = 0; k < counts.size(); ++k) c.number(counts[k], w[k], 0.0, kValue);
  }
  const Where mean = top["predicted_mean_m"];
  c.points(c.field(d, mean), mean, n, n);
  const Where cov = top["predicted_cov_m2"];
  const json& covs = c.array_at(d, cov, n, n);
  for (std::size_t k = 0; k < n; ++k) c.covariance(covs[k], cov[k]);
  const Where positions = top["predicted_positions_m"];
  const json& at = c.array_at(d, positions, n, n);
  for (std::size_t k = 0; k < n; ++k) c.points(at[k], positions[k], 0, kMaxFigureCloudPoints);
  const Where shown = top["figure_times_index"];
  const json& panels = c.array_at(d, shown, 0, kMaxFigurePanels);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const std::size_t k = c.index(panels[i], shown[i], n);
    if (at[k].empty()) c.fail(positions[k], "must hold the predicted positions of a panel");
  }
  c.each_object_at(d, top["runs"], 0, kMaxFigureRuns, [&](const json& run, const Where& w) {
    c.boolean_at(run, w["faulty"]);
    const Where observed = w["observed_m"];
    const json& o = c.array_at(run, observed, n, n);
    for (std::size_t k = 0; k < n; ++k)
      if (!o[k].is_null()) c.point(o[k], observed[k]);
    for (const char* key : {"distance_m", "mahalanobis", "p_value"}) {
      const json& v = c.array_at(run, w[key], n, n);
      const double hi = std::string(key) == "p_value" ? 1.0 : kValue;
      for (std::size_t k = 0; k < n; ++k) c.number_or_null(v[k], w[key][k], 0.0, hi);
    }
  });
}

void check_roc(const Check& c, const json& d) {
  const Where top;
  c.scoring(d, top);
  c.number_at(d, top["smooth_windows"], 0.0, kValue);
  c.each_object_at(d, top["curves"], 1, kMaxFigureCurves, [&](const json& curve, const Where& w) {
    c.number_at(curve, w["period_s"], 0.0, kTimeS);
    c.number_at(curve, w["negatives"], 0.0, kValue);
    c.number_at(curve, w["positives"], 0.0, kValue);
    const Where scores_at = w["scores"];
    const json& scores = c.object_at(curve, scores_at);
    for (const char* name : {"distance", "smoothed", "mahalanobis"}) {
      const Where sw = scores_at[name];
      const json& score = c.object_at(scores, sw);
      c.number_at(score, sw["auc"], 0.0, 1.0);
      c.number_at(score, sw["tpr_at_zero_fpr"], 0.0, 1.0);
      c.number_or_null(c.field(score, sw["zero_fpr_threshold"]), sw["zero_fpr_threshold"], 0.0,
                       kValue);
      c.each_object_at(score, sw["points"], 1, kMaxFigureRocPoints,
                       [&](const json& p, const Where& pw) {
                         c.number_at(p, pw["fpr"], 0.0, 1.0);
                         c.number_at(p, pw["tpr"], 0.0, 1.0);
                       });
    }
    c.each_object_at(curve, w["runs"], 0, kMaxFigureRuns, [&](const json& run, const Where& rw) {
      c.text_at(run, rw["tracking"]);
      c.number_or_null(c.field(run, rw["onset_s"]), rw["onset_s"], -kTimeS, kTimeS);
      c.each_object_at(run, rw["windows"], 0, kMaxFigureRunWindows,
                       [&](const json& x, const Where& ww) {
                         c.boolean_at(x, ww["skipped"]);
                         if (x["skipped"].get<bool>()) return;
                         c.number_at(x, ww["t1_s"], -kTimeS, kTimeS);
                         c.number_at(x, ww["distance_m"], 0.0, kValue);
                         c.number_at(x, ww["smoothed_m"], 0.0, kValue);
                       });
    });
  });
}

/// The file's bytes; refused when it is no regular file, or beyond kMaxFigureDataBytes (read at
/// most one byte past it, as the file may grow while it is read).
std::string read_bounded(const std::string& path) {
  return io::read_whole_file(path, kMaxFigureDataBytes, "the most a figures data file may hold");
}

struct TooDeep {};

/// The JSON text parsed, its nesting bounded while it is parsed (deep nesting would otherwise
/// exhaust the stack of the recursive copy and dump that follow).
json parse_bounded(const std::string& path, const std::string& text) {
  try {
    return json::parse(text, [](int depth, json::parse_event_t event, json&) {
      // `depth` counts the containers around the event; a new one is one level deeper.
      if ((event == json::parse_event_t::object_start ||
           event == json::parse_event_t::array_start) &&
          depth + 1 > kMaxFigureDataDepth)
        throw TooDeep{};
      return true;
    });
  } catch (const TooDeep&) {
    throw InputError::in_file(path, "JSON nested deeper than " +
                                        std::to_string(kMaxFigureDataDepth) +
                                        " levels (expected a KIND_data.json of --figures)");
  } catch (const json::exception& e) {
    // "[json.exception.parse_error.101] parse error at line 3, column 5: what" (the line from
    // the byte offset), or "[json.exception.out_of_range.406] number overflow parsing '1e400'":
    // the reason, cut short.
    std::string where;
    if (const auto* p = dynamic_cast<const json::parse_error*>(&e)) {
      const std::size_t at = std::min<std::size_t>(p->byte, text.size());
      where = "line " +
              std::to_string(1 + std::count(text.begin(),
                                            text.begin() + static_cast<std::ptrdiff_t>(at), '\n')) +
              ": ";
    }
    std::string why = e.what();
    const std::size_t column = why.find("column ");
    const std::size_t colon = why.find(": ", column == std::string::npos ? 0 : column);
    const std::size_t bracket = why.find("] ");
    if (column != std::string::npos && colon != std::string::npos) {
      why = why.substr(colon + 2);
    } else if (bracket != std::string::npos) {
      why = why.substr(bracket + 2);
    }
    if (why.size() > 160) why = why.substr(0, 160) + "...";
    std::replace(why.begin(), why.end(), '\n', ' ');
    throw InputError::in_file(
        path, "not a JSON object (expected a KIND_data.json of --figures): " + where + why);
  }
}

}  // namespace figure_data_check
}  // namespace

nlohmann::json read_figure_data(const std::string& path) {
  using namespace figure_data_check;
  const std::string text = read_bounded(path);
  if (text.empty()) throw InputError::in_file(path, "file is empty");
  json j = parse_bounded(path, text);
  if (!j.is_object())
    throw InputError::in_file(path, "not a JSON object (expected a KIND_data.json of --figures)");
  const auto kind = j.find("figure_kind");
  if (kind == j.end() || !kind->is_string())
    throw InputError::in_file(path, "no 'figure_kind' (expected a KIND_data.json of --figures)");
  const std::string& k = kind->get_ref<const std::string&>();
  const Check check(path);
  if (k == "detect") {
    check_detect(check, j);
  } else if (k == "detect_swarm") {
    check_detect_swarm(check, j);
  } else if (k == "repeats") {
    check_repeats(check, j);
  } else if (k == "roc") {
    check_roc(check, j);
  } else {
    const std::string shown = k.size() > 64 ? k.substr(0, 64) + "..." : k;
    throw InputError::in_file(path, "unknown figure_kind '" + shown + "'");
  }
  return j;
}

}  // namespace foresight
