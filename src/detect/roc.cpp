// ROC analysis of the detector (see foresight/roc.hpp).
#include "foresight/detect/roc.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>

#include "foresight/core/error.hpp"
#include "io/csv_reader.hpp"
#include "io/file_checks.hpp"

namespace foresight {
namespace {

constexpr const char* kManifestHeader = "file,fault_onset_s";
constexpr double kSecondsPerHour = 3600.0;

std::string trimmed(const std::string& s) {
  const std::size_t begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  return s.substr(begin, s.find_last_not_of(" \t\r") - begin + 1);
}

bool is_blank(const std::vector<std::string>& fields) {
  return fields.size() == 1 && trimmed(fields[0]).empty();
}

ManifestRun manifest_row(const io::CsvReader& in, const std::vector<std::string>& fields,
                         const std::filesystem::path& dir) {
  if (fields.size() != 2) {
    throw InputError::at_line(
        in.path(), in.line(),
        "row has " + std::to_string(fields.size()) + " fields, expected 2 (file,fault_onset_s)");
  }
  ManifestRun run;
  run.line = in.line();
  const std::string file = trimmed(fields[0]);
  if (file.empty()) throw InputError::at_line(in.path(), in.line(), "file name is empty");
  const std::filesystem::path p(file);
  run.file = p.is_absolute() ? file : (dir / p).lexically_normal().string();
  const std::string onset = trimmed(fields[1]);
  if (!onset.empty()) {
    const double t = in.number(onset, "fault_onset_s");
    if (t < 0.0) throw InputError::at_line(in.path(), in.line(), "fault_onset_s is negative");
    run.onset_s = t;
  }
  return run;
}

}  // namespace

std::vector<ManifestRun> read_run_manifest(const std::string& path) {
  io::require_non_empty_file(path);
  io::CsvReader in(path);
  std::vector<std::string> fields;
  if (!in.next(fields)) throw InputError::in_file(path, "file is empty");
  std::string header;
  for (std::size_t i = 0; i < fields.size(); ++i) header += (i ? "," : "") + trimmed(fields[i]);
  if (header != kManifestHeader) {
    throw InputError::at_line(path, in.line(),
                              "header is '" + header + "', expected '" + kManifestHeader + "'");
  }
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  std::vector<ManifestRun> runs;
  while (in.next(fields)) {
    if (is_blank(fields)) continue;
    runs.push_back(manifest_row(in, fields, dir));
  }
  io::require_final_line_break(path, in.line());
  if (runs.empty()) throw InputError::in_file(path, "the manifest lists no runs");
  return runs;
}

WindowLabel label_window(double t0_s, double t1_s, const std::optional<double>& onset_s) {
  if (!onset_s || t1_s <= *onset_s) return WindowLabel::healthy;
  if (t0_s >= *onset_s) return WindowLabel::faulty;
  return WindowLabel::excluded;
}

RocCurve roc_curve(const std::vector<double>& scores, const std::vector<bool>& faulty) {
  if (scores.size() != faulty.size()) throw InputError("roc: scores and labels differ in length");
  RocCurve c;
  for (const bool f : faulty) (f ? c.positives : c.negatives) += 1;
  if (c.positives == 0 || c.negatives == 0) {
    throw InputError("roc: needs at least one healthy and one faulty window (have " +
                     std::to_string(c.negatives) + " healthy, " + std::to_string(c.positives) +
                     " faulty)");
  }
  std::vector<std::size_t> order(scores.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  // Decreasing score; ties are one threshold, so their order does not matter.
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return scores[a] > scores[b]; });
  c.points.push_back({std::numeric_limits<double>::infinity(), 0.0, 0.0});
  int tp = 0, fp = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    (faulty[order[k]] ? tp : fp) += 1;
    const bool last_of_tie = k + 1 == order.size() || scores[order[k + 1]] < scores[order[k]];
    if (!last_of_tie) continue;
    c.points.push_back({scores[order[k]], double(tp) / c.positives, double(fp) / c.negatives});
  }
  for (std::size_t k = 1; k < c.points.size(); ++k) {
    const RocPoint &a = c.points[k - 1], &b = c.points[k];
    c.auc += (b.fpr - a.fpr) * (a.tpr + b.tpr) / 2.0;
  }
  for (std::size_t i = 0; i < scores.size(); ++i)
    if (!faulty[i]) c.healthy_max = std::max(c.healthy_max, scores[i]);
  c.zero_fpr_threshold = c.points.front().threshold;
  for (const RocPoint& p : c.points) {
    if (p.fpr > 0.0) break;
    c.tpr_at_zero_fpr = p.tpr;
    c.zero_fpr_threshold = p.threshold;
  }
  return c;
}

double suggested_threshold(double healthy_max, bool metres) {
  constexpr double kMargin = 1.2;
  const double step = metres ? 0.005 : 5.0;
  // The small slack keeps an exact multiple (after the margin) from rounding up one step more.
  return std::ceil(kMargin * healthy_max / step - 1e-9) * step;
}

void labelled_scores(const std::vector<LabelledRun>& runs, DetectionScore score,
                     std::vector<double>& scores, std::vector<bool>& faulty) {
  scores.clear();
  faulty.clear();
  for (const LabelledRun& r : runs) {
    for (const DetectionWindow& w : r.run.windows) {
      if (w.skipped) continue;
      const WindowLabel label = label_window(w.t0_s, w.t1_s, r.onset_s);
      if (label == WindowLabel::excluded) continue;
      scores.push_back(window_score(w, score));
      faulty.push_back(label == WindowLabel::faulty);
    }
  }
}

AlarmSummary summarise_alarms(std::vector<LabelledRun>& runs, int smooth_windows,
                              DetectionScore score, double threshold) {
  AlarmSummary s;
  s.threshold = threshold;
  double healthy_s = 0.0, latency_sum = 0.0;
  for (LabelledRun& r : runs) {
    rescore(r.run, smooth_windows, score, threshold);
    std::optional<double> latency;
    for (const DetectionWindow& w : r.run.windows) {
      if (w.skipped) continue;
      if (r.onset_s && !latency && w.fault && w.t1_s > *r.onset_s) latency = w.t1_s - *r.onset_s;
      const WindowLabel label = label_window(w.t0_s, w.t1_s, r.onset_s);
      if (label == WindowLabel::healthy) {
        s.negatives += 1;
        s.false_positives += w.fault ? 1 : 0;
        healthy_s += w.t1_s - w.t0_s;
      } else if (label == WindowLabel::faulty) {
        s.positives += 1;
        s.true_positives += w.fault ? 1 : 0;
      }
    }
    if (!r.onset_s) continue;
    s.faulty_runs += 1;
    s.latency_s.push_back(latency);
    if (!latency) continue;
    s.detected_runs += 1;
    latency_sum += *latency;
    s.max_latency_s = std::max(s.max_latency_s.value_or(*latency), *latency);
  }
  s.healthy_hours = healthy_s / kSecondsPerHour;
  if (s.healthy_hours > 0.0) s.false_alarms_per_hour = double(s.false_positives) / s.healthy_hours;
  if (s.detected_runs > 0) s.mean_latency_s = latency_sum / s.detected_runs;
  return s;
}

}  // namespace foresight
