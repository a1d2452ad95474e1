#pragma once
/// \file ROC analysis of the detector over a set of runs with known fault onsets: window labels,
/// ROC curves with scikit-learn's conventions, AUC, detection latency and false alarms.
///
/// Labels: in a run with a fault onset T, a window [t0, t1] is healthy when t1 <= T, faulty
/// when t0 >= T, and left out when it straddles T; every window of a healthy run (no onset) is
/// healthy. Skipped windows are left out.
///
/// ROC curve (as sklearn.metrics.roc_curve(y_true, y_score, drop_intermediate=False)): a window
/// is classified faulty when score >= threshold. The thresholds are the distinct scores in
/// decreasing order, preceded by +infinity (the point tpr = fpr = 0); tpr = TP / P and
/// fpr = FP / N at each. AUC is the trapezoidal area under (fpr, tpr), as sklearn.metrics.auc.
#include <optional>
#include <string>
#include <vector>

#include "foresight/detect/detector.hpp"

namespace foresight {

/// One run of a manifest.
struct ManifestRun {
  std::string file;               ///< the tracking file (relative paths resolved)
  std::optional<double> onset_s;  ///< fault onset on the run clock; unset: a healthy run
  long line = 0;                  ///< line of the manifest that names it
};

/// Reads a manifest CSV: header `file,fault_onset_s`, then one run a line, the onset empty for
/// a healthy run. Relative file paths are taken from the manifest's directory. Blank lines are
/// skipped. Throws InputError `file:line: what` for an empty or binary file, a wrong header, a
/// row without two fields, a bad onset (NaN text, negative), or no runs.
std::vector<ManifestRun> read_run_manifest(const std::string& path);

/// How a window is labelled for the ROC.
enum class WindowLabel { healthy, faulty, excluded };

/// The label of window [t0_s, t1_s] of a run with fault onset `onset_s` (see the file comment).
WindowLabel label_window(double t0_s, double t1_s, const std::optional<double>& onset_s);

/// One operating point of a ROC curve.
struct RocPoint {
  double threshold = 0.0;  ///< +infinity for the first point
  double tpr = 0.0;
  double fpr = 0.0;
};

/// A ROC curve and what it summarises to.
struct RocCurve {
  std::vector<RocPoint> points;  ///< thresholds decreasing; fpr and tpr non-decreasing
  double auc = 0.0;
  int positives = 0;  ///< faulty windows
  int negatives = 0;  ///< healthy windows
  /// Largest tpr at fpr = 0, and the lowest threshold that reaches it.
  double tpr_at_zero_fpr = 0.0;
  double zero_fpr_threshold = 0.0;
  double healthy_max = 0.0;  ///< largest score of a healthy window
};

/// The rule the default thresholds were chosen by: 1.2 times the largest score seen on healthy
/// data, rounded up to a multiple of 5 mm for a score in metres (`metres`) or of 5 for a
/// dimensionless one.
double suggested_threshold(double healthy_max, bool metres);

/// The ROC curve of `scores` against labels `faulty` (same length, finite scores). Throws
/// InputError unless there is at least one faulty and one healthy window (no curve otherwise).
RocCurve roc_curve(const std::vector<double>& scores, const std::vector<bool>& faulty);

/// A detection run with the onset of its fault.
struct LabelledRun {
  DetectionRun run;
  std::optional<double> onset_s;
};

/// How a threshold performs on a set of labelled runs.
struct AlarmSummary {
  double threshold = 0.0;
  int true_positives = 0, positives = 0;   ///< over faulty-labelled windows
  int false_positives = 0, negatives = 0;  ///< over healthy-labelled windows
  /// Alarms in healthy-labelled windows per hour of healthy-labelled windows.
  double false_alarms_per_hour = 0.0;
  double healthy_hours = 0.0;
  /// Per run with an onset, in manifest order: t1 of the first alarm with t1 > onset, minus the
  /// onset; unset when the fault was never detected.
  std::vector<std::optional<double>> latency_s;
  int faulty_runs = 0, detected_runs = 0;
  std::optional<double> mean_latency_s;  ///< over the detected runs
  std::optional<double> max_latency_s;
};

/// Scores every run's windows with (score, threshold), `smooth_windows` for the moving average,
/// and counts alarms, false alarms and latencies. The runs are rescored in place.
AlarmSummary summarise_alarms(std::vector<LabelledRun>& runs, int smooth_windows,
                              DetectionScore score, double threshold);

/// The scores and labels of every labelled, scored window of `runs` for `score` (runs must be
/// rescored for the smoothing wanted first).
void labelled_scores(const std::vector<LabelledRun>& runs, DetectionScore score,
                     std::vector<double>& scores, std::vector<bool>& faulty);

}  // namespace foresight
