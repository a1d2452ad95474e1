// `foresight roc`: ROC curves, AUC, latency and false alarms of the detector over a manifest of
// runs with known fault onsets, for one or more periods (see detect/roc.hpp).
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/detect_shared.hpp"
#include "cli/verbs.hpp"
#include "detect/roc.hpp"
#include "foresight/core/error.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "io/atomic_file.hpp"

namespace foresight::cli {
namespace {
namespace roc_verb {

struct RocOptions {
  CommonOptions common;
  DetectorFlags detector;
  std::string runs;
  std::vector<double> periods_s{10.0};
  std::string out_csv;
  std::string figures_dir;
};

std::string latency_text(const AlarmSummary& a) {
  char b[96];
  if (!a.mean_latency_s) return "never detected";
  std::snprintf(b, sizeof b, "latency mean %.1f s, max %.1f s (%d/%d runs)", *a.mean_latency_s,
                *a.max_latency_s, a.detected_runs, a.faulty_runs);
  return b;
}

void print_text(const std::vector<PeriodRoc>& results, const DetectorSettings& s) {
  for (const PeriodRoc& r : results) {
    std::printf("period %.3g s: %d healthy and %d faulty windows\n", r.period_s,
                r.curves[0].negatives, r.curves[0].positives);
    std::printf("  %-12s %7s %10s %13s %12s  %s\n", "score", "AUC", "TPR@FPR=0", "zero-FPR thr.",
                "healthy max", "at the zero-FPR threshold");
    for (const DetectionScore score : kDetectionScores) {
      const int k = static_cast<int>(score);
      const RocCurve& c = r.curves[k];
      std::printf("  %-12s %7.4f %10.3f %13.4g %12.4g  %s, %.1f false alarms/h\n",
                  to_string(score).c_str(), c.auc, c.tpr_at_zero_fpr, c.zero_fpr_threshold,
                  c.healthy_max, latency_text(r.at_zero_fpr[k]).c_str(),
                  r.at_zero_fpr[k].false_alarms_per_hour);
    }
    const AlarmSummary& a = r.operating;
    std::printf("  operating point %s >= %.4g: TPR %.3f, FPR %.3f, %.1f false alarms/h, %s\n",
                to_string(s.score).c_str(), s.threshold,
                a.positives ? double(a.true_positives) / a.positives : 0.0,
                a.negatives ? double(a.false_positives) / a.negatives : 0.0,
                a.false_alarms_per_hour, latency_text(a).c_str());
  }
}

void run_roc(const RocOptions& o) {
  if (!o.out_csv.empty()) require_writable(o.out_csv);
  if (!o.figures_dir.empty()) require_figures_possible(o.figures_dir);
  if (o.periods_s.empty()) throw InputError("--period: give at least one period");
  const Scene scene = load_scene(o.common);
  warn_without_process_noise(scene);
  // Each period its own settings: a surprise threshold from a false-alarm rate depends on it.
  std::vector<DetectorSettings> per_period;
  for (const double p : o.periods_s) {
    DetectorFlags flags = o.detector;
    flags.choices.period_s = p;
    per_period.push_back(
        detector_settings(flags, o.common.seed, o.common.threads, scene.calibration));
    warn_about_threshold(flags, per_period.back(), scene.fidelity);
  }
  const DetectorSettings& settings = per_period.front();
  const std::vector<ManifestRun> manifest = read_run_manifest(o.runs);
  const auto simulator = make_simulator(scene);
  std::vector<LabelledTrack> tracks;
  tracks.reserve(manifest.size());
  for (const ManifestRun& m : manifest)
    tracks.push_back({load_track(m.file, o.detector, scene.calibration.tracking), m.onset_s});

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<PeriodRoc> results;
  for (std::size_t k = 0; k < o.periods_s.size(); ++k) {
    results.push_back(roc_for_period(*simulator, tracks, per_period[k], o.periods_s[k]));
    if (!results.back().available) throw InputError::in_file(o.runs, results.back().reason);
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::json j = settings_json(o.common, scene);
  j["runs"] = o.runs;
  j["fidelity"] = scene.fidelity.name;
  j["samples"] = settings.samples;
  j["smooth_windows"] = settings.smooth_windows;
  add_scoring_json(j, settings.score, settings.threshold, settings.max_gap_s,
                   settings.position_noise_m);
  j["curves"] = nlohmann::json::array();
  for (const PeriodRoc& r : results) j["curves"].push_back(period_roc_json(r, false));
  j["wall_time_s"] = wall_s;
  const std::vector<std::string> figures = write_outputs(
      "roc", o.figures_dir,
      [&] {
        nlohmann::json data = j;
        data["curves"] = nlohmann::json::array();
        for (const PeriodRoc& r : results) data["curves"].push_back(period_roc_json(r, true));
        return data;
      },
      o.out_csv, [&] { return roc_curves_csv(results); }, j);
  print_outcome(
      o.common.json, j, [&] { print_text(results, settings); }, figures);
  if (!o.common.json) std::printf("%.2f s\n", wall_s);
}

void add_roc_verb(CLI::App& app) {
  auto [cmd, o] = add_model_verb<RocOptions>(
      app, "roc", "ROC curves, AUC, latency and false alarms of the detector over labelled runs",
      run_roc);
  cmd->add_option("--runs", o->runs, "manifest CSV: file,fault_onset_s (empty for healthy runs)")
      ->required();
  add_tracking_flags(*cmd, o->detector);
  add_window_flags(*cmd, o->detector);
  cmd->add_option("--period", o->periods_s, "one or more periods (s)")->capture_default_str();
  add_output_flags(*cmd, o->out_csv,
                   "write every curve to FILE.csv (period_s,score,thresholds,fpr,tpr)",
                   &o->figures_dir, "the ROC curves");
}

const bool kRegistered = register_verb(60, add_roc_verb);

}  // namespace roc_verb
}  // namespace

}  // namespace foresight::cli
