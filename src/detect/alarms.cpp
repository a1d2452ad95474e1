// Alarms of the detector over labelled runs (see foresight/detect/alarms.hpp).
#include "foresight/detect/alarms.hpp"

#include <algorithm>

namespace foresight {
namespace {

constexpr double kSecondsPerHour = 3600.0;

}  // namespace

WindowLabel label_window(double t0_s, double t1_s, const std::optional<double>& onset_s) {
  if (!onset_s || t1_s <= *onset_s) return WindowLabel::healthy;
  if (t0_s >= *onset_s) return WindowLabel::faulty;
  return WindowLabel::excluded;
}

void AlarmTally::add(double t0_s, double t1_s, bool skipped, bool flagged) {
  if (skipped) return;
  RunAlarms& a = alarms_;
  if (onset_s_ && !a.latency_s && flagged && t1_s > *onset_s_) a.latency_s = t1_s - *onset_s_;
  const bool healthy = label_window(t0_s, t1_s, onset_s_) == WindowLabel::healthy;
  if (healthy) {
    a.healthy_windows += 1;
    a.healthy_s += t1_s - t0_s;
  }
  const bool false_alarm = healthy && flagged;
  a.false_alarm_windows += false_alarm ? 1 : 0;
  a.false_alarm_episodes += false_alarm && !in_episode_ ? 1 : 0;
  in_episode_ = false_alarm;
}

RunAlarms run_alarms(const DetectionRun& run, const std::optional<double>& onset_s) {
  AlarmTally tally(onset_s);
  for (const DetectionWindow& w : run.windows) tally.add(w.t0_s, w.t1_s, w.skipped, w.fault);
  return tally.alarms();
}

AlarmSummary summarise_alarms(std::vector<LabelledRun>& runs, int smooth_windows,
                              DetectionScore score, double threshold) {
  AlarmSummary s;
  s.threshold = threshold;
  double healthy_s = 0.0, latency_sum = 0.0;
  for (LabelledRun& r : runs) {
    rescore(r.run, smooth_windows, score, threshold);
    for (const DetectionWindow& w : r.run.windows) {
      if (w.skipped || label_window(w.t0_s, w.t1_s, r.onset_s) != WindowLabel::faulty) continue;
      s.positives += 1;
      s.true_positives += w.fault ? 1 : 0;
    }
    const RunAlarms a = run_alarms(r.run, r.onset_s);
    s.negatives += a.healthy_windows;
    s.false_positives += a.false_alarm_windows;
    s.false_alarm_episodes += a.false_alarm_episodes;
    healthy_s += a.healthy_s;
    if (!r.onset_s) continue;
    s.faulty_runs += 1;
    s.latency_s.push_back(a.latency_s);
    if (!a.latency_s) continue;
    s.detected_runs += 1;
    latency_sum += *a.latency_s;
    s.max_latency_s = std::max(s.max_latency_s.value_or(*a.latency_s), *a.latency_s);
  }
  s.healthy_hours = healthy_s / kSecondsPerHour;
  if (s.healthy_hours > 0.0) s.false_alarms_per_hour = double(s.false_positives) / s.healthy_hours;
  if (s.detected_runs > 0) s.mean_latency_s = latency_sum / s.detected_runs;
  return s;
}

}  // namespace foresight
