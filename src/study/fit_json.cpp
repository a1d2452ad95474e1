#include "study/fit_json.hpp"

#include "calibrate/sweep_geometry.hpp"
#include "foresight/calibrate/ir_evaluation.hpp"
#include "foresight/calibrate/ir_ray_fit.hpp"
#include "study/result_json.hpp"

namespace foresight {
namespace {

nlohmann::json ray_parameters_json(const IrRayParameters& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const IrRayField& f : kIrRayFields) j[f.key] = p.*f.member;
  return j;
}

/// The fitted values (or their standard errors) of a motion fit, under the same keys.
nlohmann::json motion_json(const WheelGeometryCalibration& wheels, double lag_s,
                           const TrackingCalibration& pivot, double noise_steps_s) {
  return nlohmann::json{{"left_wheel_radius_m", wheels.left_wheel_radius_m},
                        {"right_wheel_radius_m", wheels.right_wheel_radius_m},
                        {"wheel_separation_m", wheels.wheel_separation_m},
                        {"lag_time_constant_s", lag_s},
                        {"pivot_x_m", pivot.pivot_x_m},
                        {"pivot_y_m", pivot.pivot_y_m},
                        {"wheel_speed_noise_steps_s", noise_steps_s}};
}

/// The residual fields of one surface, as the top-level ones of the ray fit.
nlohmann::json surface_residuals_json(const IrSurfaceResiduals& s) {
  return {{"ray_residual_rms_counts", s.rms_counts},
          {"ray_per_sensor_rms_counts", s.per_sensor_rms_counts},
          {"noise_floor_counts", s.noise_floor_counts},
          {"per_sensor_noise_floor_counts", s.per_sensor_noise_floor_counts},
          {"cells", s.cells},
          {"readings", s.readings}};
}

}  // namespace

nlohmann::json ir_refit_json(const IrRefit& refit, const std::string& surface, bool pooled) {
  nlohmann::json parameters = nlohmann::json::object();
  nlohmann::json out;
  double residual_rms = 0.0;
  if (refit.lookup) {
    nlohmann::json tables = nlohmann::json::array();
    for (const IrLookupTable& t : refit.calibration.ir_lookup.sensors)
      tables.push_back({{"distance_m", t.distance_m()},
                        {"reading", t.reading()},
                        {"noise_amplitude", t.noise_amplitude()}});
    parameters["ir_lookup"] = {{"surface", surface}, {"pooled", pooled}, {"sensors", tables}};
    out["lookup_residual_rms_counts"] = refit.lookup->rms_counts;
    residual_rms = refit.lookup->rms_counts;
  }
  if (refit.ray) {
    const IrRayFit& f = *refit.ray;
    nlohmann::json sensors = nlohmann::json::array(), errors = nlohmann::json::array();
    for (int i = 0; i < kIrSensorCount; ++i) {
      sensors.push_back(ray_parameters_json(f.model.sensors[i]));
      errors.push_back(ray_parameters_json(f.standard_error[i]));
    }
    parameters["ir_ray"] = {{"rays_per_sensor", refit.ray_options.rays_per_sensor},
                            {"max_range_m", f.model.max_range_m},
                            {"reflectance", f.model.reflectance},
                            {"reflectance_standard_error", f.reflectance_standard_error},
                            {"sensors", sensors},
                            {"standard_errors", errors}};
    out["ray_residual_rms_counts"] = f.residual_rms_counts;
    out["ray_per_sensor_rms_counts"] = f.per_sensor_rms_counts;
    out["noise_floor_counts"] = f.noise_floor_counts;
    out["reduced_chi2"] = f.reduced_chi2;
    out["converged"] = f.converged;
    nlohmann::json per_surface = nlohmann::json::object();
    for (const auto& [name, residuals] : f.per_surface)
      per_surface[name] = surface_residuals_json(residuals);
    out["per_surface"] = per_surface;
    if (f.per_surface.count(kEpuckShellSurface) != 0)
      out["per_surface"][kEpuckShellSurface]["reduced_chi2"] = f.shell_reduced_chi2;
    residual_rms = f.residual_rms_counts;
  }
  out["parameters"] = parameters;
  out["residual_rms"] = residual_rms;
  return out;
}

nlohmann::json ir_cross_validation_json(const std::vector<IrFold>& folds) {
  nlohmann::json out = nlohmann::json::object();
  for (const IrFold& f : folds)
    out[to_string(f.split)].push_back({{"fit_half", f.fit_half},
                                       {"rms_counts", f.rms_counts},
                                       {"noise_floor_counts", f.noise_floor_counts},
                                       {"ratio_to_noise_floor", f.ratio_to_noise_floor()}});
  return out;
}

nlohmann::json motion_fit_json(const MotionFit& f) {
  return {{"parameters",
           motion_json(f.wheels, f.lag_time_constant_s, f.pivot, f.wheel_speed_noise_steps_s)},
          {"standard_errors", motion_json(f.wheels_se, f.lag_time_constant_se_s, f.pivot_se,
                                          f.wheel_speed_noise_se_steps_s)},
          {"residual_rms", f.residual_rms_position_m},
          {"residual_rms_position_m", f.residual_rms_position_m},
          {"residual_rms_heading_rad", f.residual_rms_heading_rad},
          {"tracking_heading_sd_rad", f.tracking_heading_sd_rad},
          {"segments", f.segments},
          {"noise_windows", f.noise_windows},
          {"converged", f.converged}};
}

nlohmann::json spread_refit_json(const SpreadRefit& refit, const Fidelity& fidelity) {
  const SpreadFit& fit = refit.fit.fit;
  const SpreadCalibration& spread = refit.calibration.spread;
  nlohmann::json trials = nlohmann::json::array();
  for (const SpreadEvaluation& e : fit.tried) {
    nlohmann::json trial =
        forecast_summary_json(e.summary, {"mean_energy_score_m", "coverage_50", "coverage_90"});
    trial["wheel_gain_sd"] = e.noise.wheel_gain_sd;
    trial["ir_gain_sd"] = e.noise.ir_gain_sd;
    trial["mean_log_score"] = e.mean_log_score;
    trials.push_back(trial);
  }
  nlohmann::json tails = nlohmann::json::array();
  for (const TailTrial& t : refit.fit.tails) {
    tails.push_back({{"tail_dof", t.tail_dof},
                     {"wheel_gain_sd", t.best.noise.wheel_gain_sd},
                     {"ir_gain_sd", t.best.noise.ir_gain_sd},
                     {"fitted", forecast_summary_json(t.best.summary)}});
  }
  return {{"model", "spread"},
          {"fidelity", fidelity.name},
          {"preset", fidelity.preset},
          {"parameters",
           {{"tracking_position_sd_m", spread.tracking_position_sd_m},
            {"tracking_heading_sd_rad", spread.tracking_heading_sd_rad},
            {"placed_start_position_sd_m", spread.placed_start_position_sd_m},
            {"placed_start_heading_sd_rad", spread.placed_start_heading_sd_rad},
            {"wheel_gain_sd", fit.best.noise.wheel_gain_sd},
            {"ir_gain_sd", fit.best.noise.ir_gain_sd},
            {"tail_dof", fit.best.noise.tail_dof}}},
          {"fitted", forecast_summary_json(fit.best.summary)},
          {"without_process_noise", forecast_summary_json(refit.without_process_noise.summary)},
          {"residual_rms", fit.best.summary.mean_error_m},
          {"trials", trials},
          {"tails", tails}};
}

nlohmann::json motion_evaluation_json(const MotionEvaluation& ev) {
  nlohmann::json horizons = nlohmann::json::array();
  for (const MotionHorizonSummary& h : ev.horizons) {
    nlohmann::json one = forecast_summary_json(h.forecast);
    one["horizon_s"] = h.horizon_s;
    one["endpoint_error_m"] = h.endpoint_error_m;
    one["endpoint_error_rms_m"] = h.endpoint_error_rms_m;
    horizons.push_back(one);
  }
  nlohmann::json runs = nlohmann::json::array();
  for (const MotionRunEvaluation& r : ev.runs) {
    nlohmann::json per_h = nlohmann::json::array();
    for (const MotionEndpoint& e : r.horizons)
      per_h.push_back({{"horizon_s", e.horizon_s},
                       {"predicted_mean_m", e.predicted_mean_m},
                       {"observed_m", e.observed_m},
                       {"error_m", e.error_m},
                       {"mahalanobis", e.score.mahalanobis},
                       {"p_value", e.score.p_value},
                       {"log_score", e.score.log_score},
                       {"energy_score_m", e.score.energy_score_m}});
    runs.push_back({{"tracking", r.tracking},
                    {"start", {r.start.x_m, r.start.y_m, r.start.theta_rad}},
                    {"horizons", per_h}});
  }
  return {{"horizons", horizons}, {"runs", runs}};
}

nlohmann::json spread_evaluation_json(const SpreadEvaluation& e, double period_s) {
  nlohmann::json p_values = nlohmann::json::array();
  for (const ForecastScore& f : e.scores) p_values.push_back(f.p_value);
  nlohmann::json one = forecast_summary_json(e.summary);
  one["period_s"] = period_s;
  one["p_values"] = p_values;
  return one;
}

}  // namespace foresight
