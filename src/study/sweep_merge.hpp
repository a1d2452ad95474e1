#pragma once
/// \file Merging a sweep's results into tables with confidence intervals.
///
/// Jobs are pooled by group (the values of every axis but seed and run; seeds and runs are the
/// replicates). Windows are labelled as roc.hpp does (healthy when t1 <= onset, faulty when
/// t0 >= onset, left out when they straddle it; skipped windows left out). Per group:
/// - the healthy row (fault "none"), over the healthy windows of all its jobs: false alarms an
///   hour (episodes of consecutive flagged healthy windows per hour of healthy windows), the
///   shares of windows with p >= 0.1 and p >= 0.5, and the mean distance to the prediction;
/// - a row per fault label F of its runs: the AUC of the job's score with the faulty windows of
///   the F runs as positives and every healthy window of the group as negatives, the share of
///   F runs flagged after their onset, and the mean latency of those flagged.
/// Intervals: 95 % percentile bootstrap, resampling whole jobs (a run at a seed: its windows
/// are not independent) with replacement within each fault label (so every resample keeps the
/// group's mix of healthy and faulty runs), `resamples` times from a seed fixed by the group,
/// so the same results give the same bits. A statistic a resample cannot give (no detected run
/// for the latency) leaves that resample out of its interval.
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace foresight {

/// An estimate on the jobs as they are and its 95 % bootstrap interval; NaN when undefined.
struct Interval {
  double estimate = NAN;
  double low = NAN;
  double high = NAN;
};

/// One row of the tables.
struct SweepRow {
  std::vector<std::pair<std::string, std::string>> group;  ///< axis, value (spec order)
  std::string fault;  ///< "none": the healthy row of the group; else a fault label
  int jobs = 0;       ///< the group's jobs (healthy row), or those of runs with this fault
  int windows = 0;    ///< healthy windows (healthy row) or faulty windows counted
  Interval false_alarms_per_h, share_p_ge_0_1, share_p_ge_0_5, distance_m;  ///< healthy row
  Interval auc, detected_share, latency_s;                                  ///< fault rows
};

/// The merged sweep.
struct SweepTables {
  std::string spec_hash;
  int jobs = 0;
  int resamples = 0;
  std::vector<std::string> axes;  ///< the group's axes, in spec order
  std::vector<SweepRow> rows;     ///< by group (first-seen order), healthy row first
};

/// Reads every result of `results_dir` and merges them. Throws InputError naming the folder or
/// file for a folder that is not a sweep's results, a result of another spec, a broken result,
/// or missing jobs (how many, and the first).
SweepTables merge_sweep(const std::string& results_dir, int resamples = 2000);

/// The tables as CSV (one row a line; each interval as three columns: X, X_low, X_high; empty
/// where undefined), Markdown ("0.95 [0.90, 0.99]") and JSON.
std::string sweep_csv(const SweepTables& tables);
std::string sweep_markdown(const SweepTables& tables);
std::string sweep_json(const SweepTables& tables);

/// The 95 % percentile interval of `values` (sorted in place; linear interpolation between
/// order statistics); NaN when empty.
std::pair<double, double> percentile_interval(std::vector<double>& values);

}  // namespace foresight
