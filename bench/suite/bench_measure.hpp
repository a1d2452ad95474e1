#pragma once
/// \file What the speed-versus-accuracy suite measures of one level: how fast it predicts and how
/// well it explains recorded data.
///
/// Speed (predict() from the observed start of the repeats, S rollouts over H seconds, on 1 and
/// 2 threads; each measurement repeated until it has run `min_timing_s`, the fastest kept):
///     rollouts_per_s     = S / wall
///     realtime_factor    = S H / wall          (simulated robot-seconds per wall-clock second)
///     ns_per_robot_step  = wall / (S H / 10 ms) (wall-clock time per robot and control step)
///     cpu_ns_per_robot_step: the same with the process's CPU time (all threads), which load
///                        from other processes on the machine does not inflate
///     speedup            = wall(1 thread) / wall(T threads);  parallel efficiency = speedup / T
///
/// Accuracy, from a data directory laid out like ../shared/data/recorded/:
/// - repeats/healthy_*.tracking.csv: the runs' tracked poses at t = 0 give the start (mean
///   position, circular mean heading); from it the level predicts N rollouts to each time T
///   (5, 10, 15, 20 s). Endpoint error at T: |mu_T - o_T|, the predicted mean against the mean
///   of the observed positions at T. Log-likelihood at T: the mean over runs r of
///       log N(o_rT; mu_T, S_T + sigma^2 I)
///   (S_T the predicted sample covariance, sigma the tracking's position noise, which keeps it
///   invertible when rollouts barely spread). The rollouts start from the mean start with the
///   spread of a hand-placed start (the calibration's), and the coverage of the 50/90/99 %
///   predicted regions (the runs' shares with p-value >= 0.5, 0.1, 0.01) and the mean energy
///   score at T say whether the predicted spread is the runs' (forecast_score.hpp).
/// - long/*.tracking.csv: a file whose name holds `fault_at_<N>s` has its fault onset at N
///   seconds; every other file is a healthy run. The detector (detector.hpp) runs over each for
///   each period P (5, 10, 15 s); the ROC of its windows (roc.hpp labels) gives AUC and the
///   largest TPR at zero FPR. A manifest (`--runs`, run_manifest.hpp) may list the long runs and
///   their onsets instead (bench_data.hpp).
///
/// Seeds: the accuracy and detection measurements are repeated with seeds S, S+1, ..., S+K-1
/// (settings.seed, settings.seeds); every accuracy and detection value of the report is the mean
/// over the seeds, with its 95 % interval across them (bench_intervals.hpp). Speed is measured
/// once, with seed S: a timing does not depend on the seed, and the fastest of its repeats is
/// kept.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "detect/roc.hpp"
#include "foresight/core/pose.hpp"
#include "foresight/detect/detector.hpp"
#include "foresight/model/calibration.hpp"
#include "foresight/model/fidelity.hpp"
#include "foresight/rollout/simulator.hpp"
#include "suite/bench_data.hpp"
#include "suite/bench_intervals.hpp"
#include "suite/bench_levels.hpp"

namespace foresight {

/// What the suite measures and how much work it spends. Plain values; validate() checks them.
struct BenchSettings {
  int speed_samples = 100;        ///< S
  double speed_horizon_s = 10.0;  ///< H
  std::vector<int> speed_threads{1, 2};
  double min_timing_s = 0.3;   ///< each speed measurement runs at least this long
  int accuracy_samples = 100;  ///< N of the repeats' predictions
  std::vector<double> endpoint_times_s{5.0, 10.0, 15.0, 20.0};
  std::vector<double> detection_periods_s{5.0, 10.0, 15.0};
  int detection_samples = 20;  ///< rollouts per detector window
  int smooth_windows = 3;
  DetectionScore detection_score = DetectionScore::smoothed;
  double max_gap_s = 0.2;  ///< tracking gaps bridged by interpolation
  /// The tracking's noise (the calibration's spread section): sigma of every predicted
  /// observation, and the uncertainty of a tracked start.
  double position_noise_m = 0.25e-3;
  double start_position_sd_m = 0.25e-3;
  double start_heading_sd_rad = 2.6e-3;
  /// The spread of the repeats' hand-placed start about their mean start.
  double placed_position_sd_m = 0.0;
  double placed_heading_sd_rad = 0.0;
  std::uint64_t seed = 1;  ///< the first seed, and the seed of the speed measurements
  /// Seeds of the accuracy and detection measurements: seed, seed + 1, ..., seed + seeds - 1.
  int seeds = 3;
  int accuracy_threads = 0;  ///< threads of the accuracy predictions (0: all cores)
  bool measure_detection = true;
  /// CPU seconds a level along an axis may spend (0: no limit). A slow level's sample counts
  /// are scaled down to fit (see plan_level_work); the counts used are recorded with its results.
  /// The accuracy and detection shares are each seed's, so that a level measures with the same
  /// sample counts whatever the number of seeds (K seeds take up to 1/4 + 3K/4 budgets).
  double level_budget_s = 20.0;
  /// The same for the presets and peers (levels whose axis is "preset" or "peer"), the rows
  /// the table is read for.
  double preset_budget_s = 60.0;
};

/// Takes the tracking's noise and a placed start's spread from a calibration's spread section
/// (unchanged when it has none).
void apply_spread(BenchSettings& settings, const SpreadCalibration& spread);

/// Throws FieldError (naming the field) unless every count is >= 1 (seeds in [1, 1000]), every time
/// and period is a positive whole number of 10 ms control steps, and the thread counts are in [1,
/// 1024].
void validate(const BenchSettings& settings);

/// One speed measurement.
struct SpeedResult {
  int threads = 1;
  int samples = 0;
  double horizon_s = 0.0;
  int repeats = 0;      ///< predictions run; the fastest is reported
  double wall_s = 0.0;  ///< wall-clock time of the fastest
  double cpu_s = 0.0;   ///< process CPU time of the same prediction
  double rollouts_per_s = 0.0;
  double realtime_factor = 0.0;
  double ns_per_robot_step = 0.0;
  double cpu_ns_per_robot_step = 0.0;
};

/// Times predict(simulator) from `start` with `samples` rollouts over `horizon_s` on `threads`
/// threads, repeating until `min_timing_s` has passed (at least twice), and keeps the fastest.
SpeedResult measure_speed(const Simulator& simulator, const Pose2& start, int samples,
                          double horizon_s, int threads, double min_timing_s, std::uint64_t seed);

/// Accuracy of the predicted endpoint at one time of the repeats.
struct EndpointAccuracy {
  double time_s = 0.0;
  int observed_runs = 0;  ///< runs tracked at t = 0 and at time_s
  std::array<double, 2> observed_mean_m{};
  std::array<double, 2> predicted_mean_m{};
  std::array<std::array<double, 2>, 2> predicted_cov_m2{};
  double error_m = 0.0;              ///< |predicted mean - observed mean|
  double log_likelihood = 0.0;       ///< mean over runs, nats (see the file comment)
  std::array<double, 3> coverage{};  ///< shares of runs in the 50/90/99 % predicted regions
  double energy_score_m = 0.0;       ///< mean over runs
};

/// The mean start of the repeats (tracked pose at t = 0 of each run that has one: mean
/// position, circular mean heading). Throws InputError when no run is tracked at t = 0.
Pose2 repeats_start(const BenchData& data, double max_gap_s);

/// Endpoint error and log-likelihood at each of settings.endpoint_times_s (empty when the data
/// has no repeats). Throws InputError when the simulator refuses the start.
std::vector<EndpointAccuracy> measure_endpoints(const Simulator& simulator, const BenchData& data,
                                                const BenchSettings& settings);

/// Detection quality for one period.
struct DetectionAccuracy {
  double period_s = 0.0;
  bool available = false;  ///< false: no faulty or no healthy window to build a ROC from
  std::string reason;      ///< when !available: why
  /// When available, the ROC of the settings' score: its area, its TPR at zero FPR and its
  /// window counts (from a report, those alone: no points).
  RocCurve curve;
};

/// The detector over every long run for each of settings.detection_periods_s, and its ROC.
std::vector<DetectionAccuracy> measure_detection(const Simulator& simulator, const BenchData& data,
                                                 const BenchSettings& settings);

/// The work one level does: the settings' counts, scaled down for a slow level.
struct LevelWork {
  double pilot_cpu_ns_per_robot_step = 0.0;  ///< measured by one short rollout
  int speed_samples = 0;
  int accuracy_samples = 0;
  int detection_samples = 0;   ///< 0: detection skipped (see detection_note)
  std::string detection_note;  ///< why detection was skipped, when it was
};

/// Plans a level's work within `budget_s` of CPU time (0: no limit) from its cost per robot-step
/// `cpu_s_per_step` (measured by a pilot rollout): a quarter of the budget for the speed
/// measurements (each at least twice, on every thread count), a quarter for the repeats'
/// predictions, half for the detector over `long_run_steps` (the long runs' control steps
/// summed over the periods). Counts are the settings' when they fit; else scaled down, to at
/// least the largest thread count (speed) and 10 (accuracy); detection is skipped when fewer
/// than 2 rollouts a window would fit.
LevelWork plan_level_work(const BenchSettings& settings, double budget_s, double cpu_s_per_step,
                          std::int64_t long_run_steps);

/// The accuracy and detection measured with one seed.
struct SeedAccuracy {
  std::uint64_t seed = 0;
  std::vector<EndpointAccuracy> endpoints;
  std::vector<DetectionAccuracy> detection;

  /// The endpoint at `time_s`, or null.
  const EndpointAccuracy* endpoint_at(double time_s) const;
  /// The detection of period `period_s` when it has a ROC, else null.
  const DetectionAccuracy* detection_at(double period_s) const;
  /// Mean endpoint error over the times measured (NaN when none).
  double endpoint_error_m() const;
  /// Mean log-likelihood over the times measured (NaN when none).
  double log_likelihood() const;
  /// Mean coverage of the 50/90/99 % region (`level` 0, 1, 2) over the times (NaN when none).
  double coverage(int level) const;
  /// Mean energy score over the times measured (NaN when none).
  double energy_score_m() const;
  /// Mean AUC over the periods with a ROC (NaN when none).
  double auc() const;
};

/// Everything measured for one level.
struct LevelResult {
  std::string name;
  std::string axis;
  std::string source = "foresight";  ///< who measured it: foresight, or a peer's program
  Fidelity fidelity;
  bool available = true;  ///< false: the level could not be built (unavailable_reason)
  std::string unavailable_reason;
  std::vector<SpeedResult> speed;   ///< one per thread count
  std::vector<SeedAccuracy> seeds;  ///< accuracy and detection, one per seed, in seed order
  LevelWork work;                   ///< the sample counts used (the same for every seed)
  double measure_wall_s = 0.0;      ///< how long measuring this level took

  /// The speed measured on `threads` threads, or null.
  const SpeedResult* speed_on(int threads) const;
  /// A value of each seed's measurements (NaN where a seed has none), its mean over the seeds
  /// and its 95 % interval, clipped to `range`.
  template <typename Value>
  SeedInterval across_seeds(Value value_of_seed, ValueRange range) const {
    std::vector<double> v;
    v.reserve(seeds.size());
    for (const SeedAccuracy& s : seeds) v.push_back(value_of_seed(s));
    return seed_interval(v, range);
  }
  /// The means over the seeds of SeedAccuracy's values of the same names.
  SeedInterval endpoint_error_m() const;
  SeedInterval log_likelihood() const;
  SeedInterval coverage(int level) const;
  SeedInterval energy_score_m() const;
  SeedInterval auc() const;
  /// wall(1 thread) / wall(`threads` threads) (NaN when either is missing).
  double speedup(int threads) const;
};

/// Measures `simulator` as level `level`: a pilot rollout, then (with the counts of
/// plan_level_work, within the preset or the level budget) speed on each thread count, and for
/// each of the settings' seeds the endpoints and detection. The same settings give the same
/// accuracy and detection bits for any accuracy_threads.
LevelResult measure_level(const BenchLevel& level, const Simulator& simulator,
                          const BenchData& data, const BenchSettings& settings);

/// A level that could not be built, with why.
LevelResult unavailable_level(const BenchLevel& level, const std::string& reason);

/// Cost against one work parameter, for the scaling table.
struct ScalingPoint {
  std::string parameter;  ///< "samples", "horizon_s" or "threads"
  double value = 0.0;
  SpeedResult speed;
};

/// Cost of `simulator` against samples (1, 10, 100, 1000 at the settings' horizon), horizon
/// (1, 5, 10, 20 s at the settings' samples) and threads (the settings' thread counts).
std::vector<ScalingPoint> measure_scaling(const Simulator& simulator, const Pose2& start,
                                          const BenchSettings& settings);

}  // namespace foresight
