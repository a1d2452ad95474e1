#pragma once
/// \file Refitting sections of a calibration from recorded data, keeping the others: what
/// `foresight calibrate ir`, `calibrate motion` and `calibrate spread` write, and what the Python
/// module's calibrate_ir, calibrate_motion and calibrate_spread return.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "foresight/calibrate/ir_evaluation.hpp"
#include "foresight/calibrate/ir_ray_fit.hpp"
#include "foresight/calibrate/ir_sweep.hpp"
#include "foresight/calibrate/motion_fit.hpp"
#include "foresight/calibrate/spread_fit.hpp"
#include "foresight/export.hpp"
#include "foresight/model/arena.hpp"
#include "foresight/model/calibration.hpp"
#include "foresight/model/robot_model.hpp"

namespace foresight {

/// Which IR models a refit fits.
enum class IrModels { lookup, ray, both };

/// "lookup", "ray" or "both"; throws FieldError (model) otherwise.
FORESIGHT_API IrModels parse_ir_models(const std::string& text);

/// How the IR models are fitted.
struct IrRefitOptions {
  std::string surface = "arena_wall";  ///< the surface the lookup tables are measured on
  bool pooled = false;                 ///< one lookup table for all sensors
  IrModels models = IrModels::both;
  int rays_per_sensor = 0;  ///< of the ray model; 0: the raycast preset's
};

/// What an IR refit found.
struct IrRefit {
  Calibration calibration;  ///< the base with the fitted sections replaced
  /// With the lookup model: the fitted tables on the face-on readings they were fitted to.
  std::optional<IrEvaluation> lookup;
  std::optional<IrRayFit> ray;  ///< with the ray model: its fit
  IrRayFitOptions ray_options;  ///< with the ray model: how it was fitted (rays resolved from 0)
};

/// Fits the IR models `options` asks for to `sweep` (read from `origin`) and puts them into
/// `base`; the ray model keeps the base's range when it has a ray model. Throws FieldError
/// (rays_per_sensor) outside [0, 64], InputError (naming `origin`) where a fit fails.
FORESIGHT_API IrRefit refit_ir(const std::vector<SweepReading>& sweep,
                               const IrRefitOptions& options, Calibration base,
                               const std::string& origin);

/// Reads the motion fit's runs: tracking[i] (its pivot: a zero pivot) with its on-board log
/// onboard[i], checked to belong together (check_matching_logs). Throws FieldError (tracking)
/// for no run, (onboard) unless the two lists are as long, and InputError for a bad file.
FORESIGHT_API std::vector<MotionRun> load_motion_runs(const std::vector<std::string>& tracking,
                                                      const std::vector<std::string>& onboard,
                                                      const std::string& body, UpAxis up);

/// What a motion refit found.
struct MotionRefit {
  Calibration calibration;  ///< the base with wheels, lag, wheel noise and pivot replaced
  MotionFit fit;
};

/// Fits the motion model to `runs` (fit_motion, default options; `nominal` and `arena` give the
/// starting geometry and the free radius) and puts it into `base`.
FORESIGHT_API MotionRefit refit_motion(const std::vector<MotionRun>& runs,
                                       const RobotModel& nominal, const Arena& arena,
                                       Calibration base, const std::string& origin);

/// How the spread section is refitted.
struct SpreadRefitOptions {
  std::vector<double> periods_s{5.0, 10.0};  ///< the windows' periods (whole control steps)
  int samples = 100;                         ///< rollouts per window
  std::uint64_t seed = 1;
  int threads = 0;
  double max_gap_s = 0.2;          ///< tracking gaps bridged at a window's ends
  double wheel_gain_time_s = 0.0;  ///< the wheel gains' drift, held fixed (0: none)
  /// The tail, held fixed; unset: each of kTailDofCandidates fitted (fit_spread_and_tail).
  std::optional<double> tail_dof;
};

/// What a spread refit found.
struct SpreadRefit {
  /// The base with its spread section refitted: the tracking's noise pooled over every run, the
  /// placed start's spread (with at least 3 repeats), and the process noise of the scene's
  /// fidelity preset.
  Calibration calibration;
  SpreadTailFit fit;  ///< the fit (tails: every tail tried, empty for a fixed tail)
  SpreadEvaluation without_process_noise;  ///< the windows predicted with none
};

/// Refits the spread of `scene` (its fidelity, its calibration as the base) to `runs`, whose
/// last `repeats` are healthy runs from one hand-placed start (their starts give its spread).
/// Throws FieldError (runs) when no run holds three equally spaced frames, and what
/// placed_start_spread (naming `repeats_origin`) and fit_spread (naming `origin`) throw.
FORESIGHT_API SpreadRefit refit_spread(const Scene& scene, const std::vector<LabelledTrack>& runs,
                                       std::size_t repeats, const SpreadRefitOptions& options,
                                       const std::string& origin,
                                       const std::string& repeats_origin);

}  // namespace foresight
