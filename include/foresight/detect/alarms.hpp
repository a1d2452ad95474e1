#pragma once
/// \file Alarms of the detector over runs with known fault onsets: when a fault is first flagged
/// (the latency after its onset), and the false alarms before it.
///
/// Labels: in a run with a fault onset T, a window [t0, t1] is healthy when t1 <= T, faulty when
/// t0 >= T, and left out when it straddles T; every window of a healthy run (no onset) is
/// healthy. A window raises its alarm at its end t1. A run's latency is t1 of its first flagged
/// window with t1 > onset, minus the onset. A false alarm is a flagged window labelled healthy;
/// consecutive flagged healthy windows (skipped windows between them aside) are one episode.
#include <optional>
#include <string>
#include <vector>

#include "foresight/detect/detector.hpp"
#include "foresight/export.hpp"

namespace foresight {

/// How a window is labelled for the ROC.
enum class WindowLabel { healthy, faulty, excluded };

/// The label of window [t0_s, t1_s] of a run with fault onset `onset_s` (see the file comment).
FORESIGHT_API WindowLabel label_window(double t0_s, double t1_s,
                                       const std::optional<double>& onset_s);

/// The alarms of one run.
struct RunAlarms {
  std::optional<double> latency_s;  ///< unset: no alarm after the onset (or no onset)
  int healthy_windows = 0;          ///< scored windows labelled healthy
  int false_alarm_windows = 0;      ///< flagged windows labelled healthy
  int false_alarm_episodes = 0;     ///< runs of consecutive flagged healthy windows
  double healthy_s = 0.0;           ///< the length of the windows labelled healthy
};

/// Counts a run's alarms window by window, in index order, by the rule of the file comment: the
/// one place batch detection (run_alarms), live detection (detect --follow) and a sweep's merge
/// decide a run's latency and false alarms.
class FORESIGHT_API AlarmTally {
 public:
  explicit AlarmTally(std::optional<double> onset_s) : onset_s_(onset_s) {}
  /// Window [t0_s, t1_s], flagged or not; a skipped window counts for nothing.
  void add(double t0_s, double t1_s, bool skipped, bool flagged);
  const RunAlarms& alarms() const { return alarms_; }

 private:
  std::optional<double> onset_s_;
  RunAlarms alarms_;
  bool in_episode_ = false;
};

/// The alarms of `run` (as scored) for a fault with onset `onset_s` (unset: a healthy run).
FORESIGHT_API RunAlarms run_alarms(const DetectionRun& run, const std::optional<double>& onset_s);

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
  int false_alarm_episodes = 0;  ///< runs of consecutive flagged healthy windows, all runs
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
FORESIGHT_API AlarmSummary summarise_alarms(std::vector<LabelledRun>& runs, int smooth_windows,
                                            DetectionScore score, double threshold);

}  // namespace foresight
