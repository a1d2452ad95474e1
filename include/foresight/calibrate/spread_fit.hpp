#pragma once
/// \file Fitting a fidelity's process noise (calibration.hpp ProcessNoise) so that its predicted
/// distributions spread as the recorded robot does.
///
/// Data: the healthy windows of recorded runs. For each period P, a run's windows start at
/// t0 = its first frame + i P and end at t1 = t0 + P; a window is healthy when t1 <= the run's
/// fault onset (every window of a healthy run). Each window is predicted as the detector does:
/// N rollouts from the tracked pose at t0 (with the tracking's uncertainty), scored against the
/// tracked position at t1 (forecast_score.hpp, with the tracking's noise).
/// Fit: the wheel-gain and IR-gain standard deviations that maximise the mean log score over
/// every window and period, found on a grid and refined by golden-section search along each
/// axis in turn. The rollouts draw the same numbers at every trial (common random numbers), so
/// the objective is smooth in the two parameters.
/// The tail (ProcessNoise::tail_dof) is either held fixed or chosen (fit_spread_and_tail): the
/// log score sees the endpoints' mean and covariance only, not how peaked their distribution
/// is, so each candidate tail is fitted as above and the one whose windows' p-values are
/// closest to uniform (ForecastSummary::p_value_cramer_von_mises) is kept.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "foresight/export.hpp"
#include "foresight/model/calibration.hpp"
#include "foresight/model/scene.hpp"
#include "foresight/predict/forecast_score.hpp"
#include "foresight/track/tracked_pose.hpp"

namespace foresight {

/// One healthy stretch of a tracked run.
struct SpreadWindow {
  std::string source;
  double t0_s = 0.0;
  double horizon_s = 0.0;
  Pose2 start;                         ///< robot centre at t0
  std::array<double, 2> observed_m{};  ///< robot centre at t0 + horizon
};

/// The healthy windows of `runs` for each of `periods_s`, skipping those without a tracked pose
/// (gaps up to `max_gap_s` bridged) at either end. Periods must be whole control steps.
FORESIGHT_API std::vector<SpreadWindow> healthy_windows(const std::vector<LabelledTrack>& runs,
                                                        const std::vector<double>& periods_s,
                                                        double max_gap_s);

/// How the windows are predicted and scored.
struct SpreadSettings {
  int samples = 100;
  std::uint64_t seed = 1;
  int threads = 0;
  double start_position_sd_m = 0.0;  ///< the tracked start's uncertainty
  double start_heading_sd_rad = 0.0;
  double observation_sd_m = 0.0;    ///< the tracking's position noise (> 0)
  double max_wheel_gain_sd = 0.05;  ///< the search's bounds
  double max_ir_gain_sd = 0.5;
  double wheel_gain_time_s = 0.0;  ///< the drift's correlation time, held fixed (0: none)
  double tail_dof = 0.0;           ///< ProcessNoise::tail_dof, held fixed
};

/// The settings of windows predicted with `samples` rollouts from `seed` on `threads`, the
/// tracking's noise of `spread` as the start's uncertainty and the observation noise.
FORESIGHT_API SpreadSettings spread_settings(const SpreadCalibration& spread, int samples,
                                             std::uint64_t seed, int threads);

/// The windows predicted with one process noise.
struct SpreadEvaluation {
  ProcessNoise noise;
  double mean_log_score = 0.0;  ///< the fit's objective
  ForecastSummary summary;
  std::vector<ForecastScore> scores;  ///< one per window, in order
};

/// Predicts every window with `scene` (its fidelity) and process noise `noise` in place of the
/// calibration's. Throws InputError for a start the simulator refuses.
FORESIGHT_API SpreadEvaluation evaluate_spread(const Scene& scene, const ProcessNoise& noise,
                                               const std::vector<SpreadWindow>& windows,
                                               const SpreadSettings& settings);

/// The fit.
struct SpreadFit {
  SpreadEvaluation best;
  std::vector<SpreadEvaluation> tried;  ///< every trial, in order (without their scores)
};

/// Fits the process noise of `scene`'s fidelity to `windows`. Throws FieldError for a
/// wheel_gain_time_s outside [0, 3600] s or a tail_dof outside [0, 30] (the calibration
/// file's bounds), and InputError (naming `origin`) when there are fewer than 10 windows.
FORESIGHT_API SpreadFit fit_spread(const Scene& scene, const std::vector<SpreadWindow>& windows,
                                   const SpreadSettings& settings, const std::string& origin);

/// The tails fit_spread_and_tail tries by default: normal gains and Student-t gains of 1 to 5
/// degrees of freedom, finest where the recorded robot's lie.
inline constexpr double kTailDofCandidates[] = {0.0, 1.0, 1.25, 1.5, 1.75, 2.0, 3.0, 5.0};

/// One tail tried by fit_spread_and_tail: its fit's best evaluation (without its scores).
struct TailTrial {
  double tail_dof = 0.0;
  SpreadEvaluation best;
};

/// The fit with its tail chosen.
struct SpreadTailFit {
  SpreadFit fit;                 ///< the chosen tail's fit
  std::vector<TailTrial> tails;  ///< every tail tried, in order
};

/// fit_spread with settings.tail_dof set to each of `tail_dofs` in turn, keeping the fit whose
/// windows' p-values have the smallest Cramer-von Mises distance from uniform (the first of
/// equals). Throws as fit_spread does, and FieldError for no candidate or one outside [0, 30].
FORESIGHT_API SpreadTailFit fit_spread_and_tail(const Scene& scene,
                                                const std::vector<SpreadWindow>& windows,
                                                const SpreadSettings& settings,
                                                const std::vector<double>& tail_dofs,
                                                const std::string& origin);

/// The spread of hand-placed starts: for the poses `starts` of runs meant to start at one pose,
/// the standard deviation of their positions (per coordinate, pooled) and headings about their
/// mean, less the tracking's own noise (`tracking`), which each tracked start also carries.
/// Throws InputError (naming `origin`) for fewer than 3 starts.
FORESIGHT_API std::array<double, 2> placed_start_spread(const std::vector<Pose2>& starts,
                                                        double tracking_position_sd_m,
                                                        double tracking_heading_sd_rad,
                                                        const std::string& origin);

}  // namespace foresight
