#pragma once
/// \file Fitting the ray IR model (ir_ray_model.hpp) to a sweep (ir_sweep.hpp).
///
/// Each sweep cell (sensor i, distance d, sheet angle a, surface s; n readings with mean y and
/// sample standard deviation sd) is explained by the sweep geometry (sweep_geometry.hpp) and the
/// ray model with the ray count of the simulators:
///     mu(cell) = E[clamp(R_i(d, a, rho_s) + sigma_i(R) N(0, 1), 0, 4095)]
/// (expected_ray_reading; saturated cells thereby pull only as far as the clamp allows).
/// 1. Mean parameters (gain, offset, falloff knee, exponent and shape, angle exponents, beam width,
///    mounting error) of every sensor and the reflectance of every surface but the reference
///    one (rho = 1) are fitted jointly by nonlinear least squares (Ceres, Levenberg-Marquardt)
///    on the cell residuals
///        r = (y - mu) / (sigma_i(y) / sqrt(n))
///    under a Huber loss of scale `robust_scale` (a cell off by more is down-weighted, not
///    ignored); sigma_i is the current noise model, held fixed during this step.
/// 2. The noise model sigma = floor_i + fraction_i (R - offset_i) of every sensor is fitted to
///    the cells with no clamped reading and at least 3 readings, on the residuals
///        r = (sd - c4(n) sigma_i(y)) / (sigma'_i(y) / sqrt(2 (n - 1)))
///    (c4(n) sigma is the mean of the sample standard deviation of n normal readings, and
///    sigma' / sqrt(2 (n - 1)) its large-sample standard error, with sigma' the previous round's
///    estimate, held fixed; three rounds), same robust loss.
/// Steps 1 and 2 alternate `passes` times, on the cells of flat sheets only.
/// 3. When the sweep holds cells against another e-puck's shell (surface kEpuckShellSurface,
///    sweep_geometry.hpp), the shell's reflectance rho_shell is fitted last, every sensor's
///    parameters held at steps 1-2's: each shell cell's mean about
///        mu = E[clamp(offset_i + rho_shell (R_i(d, b, 1) - offset_i) + noise)]
///    where R_i(d, b, 1) is the sensor's fan cast against the cylinder (shell_mean_reading, the
///    same rays, incidence and falloff terms the simulators use, reflectance 1), on the residuals
///    of step 1 (Ceres, same robust loss). Its standard error is conditional on the sensors'
///    parameters. The flat-sheet fit therefore gives the same bytes with or without shell cells.
/// Standard errors come from the Jacobian at the
/// optimum ((J^T J)^-1, equilibrated, pseudo-inverse), multiplied by sqrt(max(1, chi^2 / dof)) so
/// that a misfit widens them honestly.
#include <array>
#include <map>
#include <string>
#include <vector>

#include "foresight/calibrate/ir_sweep.hpp"
#include "foresight/export.hpp"
#include "foresight/sensor/ir_ray_model.hpp"

namespace foresight {

/// Settings of the fit.
struct IrRayFitOptions {
  int rays_per_sensor = 7;                       ///< rays of the fan (take the fidelity's)
  double max_range_m = 0.12;                     ///< rays beyond this see nothing
  std::string reference_surface = "arena_wall";  ///< reflectance 1 by definition
  double robust_scale = 3.0;                     ///< Huber scale, in standard errors of a cell
  int passes = 2;                                ///< mean fit / noise fit alternations
  int max_iterations = 200;                      ///< per Ceres solve
};

/// Residuals of one surface's readings about the fitted model (counts).
struct IrSurfaceResiduals {
  double rms_counts = 0.0;                                     ///< its readings about mu
  std::array<double, kIrSensorCount> per_sensor_rms_counts{};  ///< the same, per sensor
  double noise_floor_counts = 0.0;  ///< its RMS within-cell spread (the best possible)
  std::array<double, kIrSensorCount> per_sensor_noise_floor_counts{};  ///< the same, per sensor
  int cells = 0;
  long readings = 0;
};

/// What a fit found.
struct IrRayFit {
  IrRayModel model;  ///< the fitted parameters, every sensor and surface of the sweep
  /// One standard error for each parameter of each sensor (same fields, same units).
  std::array<IrRayParameters, kIrSensorCount> standard_error{};
  std::map<std::string, double> reflectance_standard_error;    ///< reference surface: 0
  std::array<double, kIrSensorCount> per_sensor_rms_counts{};  ///< readings about mu, per sensor
  double residual_rms_counts = 0.0;                            ///< all readings about mu
  double noise_floor_counts = 0.0;  ///< the sweep's RMS within-cell spread (the best possible)
  double reduced_chi2 = 0.0;        ///< of the last mean fit (un-robustified), chi^2 / dof
  /// Every surface's residuals, by surface name.
  std::map<std::string, IrSurfaceResiduals> per_surface;
  /// Step 3's reduced chi^2 (un-robustified) over the shell cells; 0 without them.
  double shell_reduced_chi2 = 0.0;
  int cells = 0;           ///< cells fitted
  long readings = 0;       ///< readings fitted
  bool converged = false;  ///< every Ceres solve reported convergence
};

/// Fits the ray model to `sweep`. Throws InputError (naming `origin`) when a sensor has fewer
/// flat-sheet cells than twice its 9 parameters, has no cell on the reference surface, when the
/// reference surface is absent, when the sweep holds a single shell cell, or when a solve fails.
FORESIGHT_API IrRayFit fit_ray_model(const std::vector<SweepReading>& sweep,
                                     const IrRayFitOptions& options, const std::string& origin);

/// The model's expected reading mu (counts) for one cell of a sweep: the fan of `rays` rays of
/// sensor `cell.sensor` facing the cell's sheet, or the shell for a shell cell (see above). Throws
/// InputError when the model has no reflectance for the cell's surface.
FORESIGHT_API double expected_sweep_reading(const IrRayModel& model, int rays,
                                            const SweepCell& cell);

}  // namespace foresight
