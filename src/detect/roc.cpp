// ROC analysis of the detector (see detect/roc.hpp).
#include "detect/roc.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <string>

#include "foresight/core/error.hpp"

namespace foresight {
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

PeriodRoc roc_for_period(const Simulator& simulator, const std::vector<LabelledTrack>& tracks,
                         DetectorSettings settings, double period_s) {
  PeriodRoc r;
  r.period_s = period_s;
  settings.period_s = period_s;
  validate(settings);
  for (const LabelledTrack& t : tracks)
    r.runs.push_back({detect(simulator, t.track, settings), t.onset_s});
  std::vector<double> scores;
  std::vector<bool> faulty;
  for (const DetectionScore score : kDetectionScores) {
    labelled_scores(r.runs, score, scores, faulty);
    const auto positives = std::count(faulty.begin(), faulty.end(), true);
    if (positives == 0 || positives == std::ptrdiff_t(faulty.size())) {
      std::ostringstream s;
      s << "no " << (positives == 0 ? "faulty" : "healthy") << " window among the runs at period "
        << period_s << " s (have " << faulty.size() - std::size_t(positives) << " healthy, "
        << positives << " faulty)";
      r.reason = s.str();
      return r;
    }
    const int k = static_cast<int>(score);
    r.curves[k] = roc_curve(scores, faulty);
    r.at_zero_fpr[k] =
        summarise_alarms(r.runs, settings.smooth_windows, score, r.curves[k].zero_fpr_threshold);
  }
  r.available = true;
  r.operating =
      summarise_alarms(r.runs, settings.smooth_windows, settings.score, settings.threshold);
  return r;
}

std::string roc_curves_csv(const std::vector<PeriodRoc>& results) {
  std::ostringstream s;
  s.precision(17);
  s << "period_s,score,thresholds,fpr,tpr\n";
  for (const PeriodRoc& r : results) {
    for (const DetectionScore score : kDetectionScores) {
      for (const RocPoint& p : r.curves[static_cast<int>(score)].points) {
        s << r.period_s << "," << to_string(score) << ",";
        if (std::isfinite(p.threshold)) {
          s << p.threshold;
        } else {
          s << "inf";
        }
        s << "," << p.fpr << "," << p.tpr << "\n";
      }
    }
  }
  return s.str();
}

}  // namespace foresight
