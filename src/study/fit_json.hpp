#pragma once
// The JSON records of the calibration fits and evaluations (`foresight calibrate ir|motion|spread
// --json`, `evaluate motion|spread --json`, see ../shared/spec/cli.md): what a fit found, its
// standard errors and residuals; how a model forecasts recorded runs. The front end adds what
// it was given (the files read and written) beside it.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "calibrate/ir_cross_validation.hpp"
#include "calibrate/motion_evaluation.hpp"
#include "foresight/calibrate/motion_fit.hpp"
#include "foresight/calibrate/refit.hpp"
#include "foresight/calibrate/spread_fit.hpp"
#include "foresight/model/fidelity.hpp"

namespace foresight {

/// An IR refit: `parameters` (ir_lookup on `surface`, pooled or not, and ir_ray with its
/// standard errors, each for the models fitted), the residuals (lookup_residual_rms_counts;
/// ray_residual_rms_counts, ray_per_sensor_rms_counts, noise_floor_counts, reduced_chi2,
/// converged) and residual_rms (the ray model's, else the lookup's, counts).
nlohmann::json ir_refit_json(const IrRefit& refit, const std::string& surface, bool pooled);

/// The ray model's cross-validation: per split ({"repeats": [...], "cells": [...]}) each fold's
/// fit half, RMS, noise floor and their ratio.
nlohmann::json ir_cross_validation_json(const std::vector<IrFold>& folds);

/// A motion fit: `parameters` and `standard_errors` under the same keys (wheel radii and
/// separation in m, lag in s, pivot in m, wheel speed noise in steps/s), the residuals, the
/// tracking's heading noise, segments, noise windows and whether it converged.
nlohmann::json motion_fit_json(const MotionFit& fit);

/// A spread refit of `fidelity`: the fitted spread section as `parameters`, the fitted and the
/// process-noise-free forecast summaries, every trial and tail tried.
nlohmann::json spread_refit_json(const SpreadRefit& refit, const Fidelity& fidelity);

/// A motion evaluation: `horizons`, per horizon its forecast summary with horizon_s and the
/// endpoint errors (m), and `runs`, per run its start and per horizon the predicted and
/// observed endpoints and scores.
nlohmann::json motion_evaluation_json(const MotionEvaluation& evaluation);

/// A spread evaluation over the windows of `period_s`: its forecast summary with period_s and
/// every window's p-value.
nlohmann::json spread_evaluation_json(const SpreadEvaluation& evaluation, double period_s);

}  // namespace foresight
