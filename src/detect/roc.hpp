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

#include "detect/run_manifest.hpp"
#include "foresight/detect/alarms.hpp"
#include "foresight/detect/detector.hpp"
#include "foresight/rollout/simulator.hpp"
#include "foresight/track/tracked_pose.hpp"

namespace foresight {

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

/// The scores and labels of every labelled, scored window of `runs` for `score` (runs must be
/// rescored for the smoothing wanted first).
void labelled_scores(const std::vector<LabelledRun>& runs, DetectionScore score,
                     std::vector<double>& scores, std::vector<bool>& faulty);

/// The detector over labelled runs at one period, and what the ROC makes of its windows.
struct PeriodRoc {
  double period_s = 0.0;
  std::vector<LabelledRun> runs;  ///< one per track, in order, rescored for `operating`
  /// false: no healthy or no faulty window, so no curve (`reason` says which is missing).
  bool available = false;
  std::string reason;
  RocCurve curves[kDetectionScoreCount];           ///< per DetectionScore, when available
  AlarmSummary at_zero_fpr[kDetectionScoreCount];  ///< each score at its zero-FPR threshold
  AlarmSummary operating;                          ///< the settings' score and threshold
};

/// Runs the detector (`settings` with period `period_s`) over every track and builds the ROC
/// of each score. Throws InputError for bad settings and what detect() refuses (a run shorter
/// than one period among them).
PeriodRoc roc_for_period(const Simulator& simulator, const std::vector<LabelledTrack>& tracks,
                         DetectorSettings settings, double period_s);

/// The curves of every period as CSV with scikit-learn's column names, one row per threshold:
/// period_s,score,thresholds,fpr,tpr (the first threshold, +infinity, as "inf"), what
/// `foresight roc --out` writes.
std::string roc_curves_csv(const std::vector<PeriodRoc>& results);

}  // namespace foresight
