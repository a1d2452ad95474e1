#include "foresight/calibrate/refit.hpp"

#include <utility>

#include "foresight/core/error.hpp"
#include "foresight/model/fidelity.hpp"
#include "foresight/track/onboard_log.hpp"

namespace foresight {

IrModels parse_ir_models(const std::string& text) {
  if (text == "lookup") return IrModels::lookup;
  if (text == "ray") return IrModels::ray;
  if (text == "both") return IrModels::both;
  throw FieldError("model", "expected lookup, ray or both, got '" + text + "'");
}

IrRefit refit_ir(const std::vector<SweepReading>& sweep, const IrRefitOptions& options,
                 Calibration base, const std::string& origin) {
  if (options.rays_per_sensor < 0 || options.rays_per_sensor > 64) {
    throw FieldError("rays_per_sensor", "must be in [0, 64] (0: the raycast preset's)");
  }
  IrRefit out;
  out.calibration = std::move(base);
  Calibration& c = out.calibration;
  if (options.models != IrModels::ray) {
    c.ir_lookup = fit_lookup_model(sweep, options.surface, options.pooled, origin);
    out.lookup = evaluate_lookup_model(c.ir_lookup, face_on_readings(sweep, options.surface));
  }
  if (options.models != IrModels::lookup) {
    IrRayFitOptions& fo = out.ray_options;
    fo.rays_per_sensor = options.rays_per_sensor > 0 ? options.rays_per_sensor
                                                     : fidelity_preset("raycast").rays_per_sensor;
    if (c.has_ir_ray) fo.max_range_m = c.ir_ray.max_range_m;
    out.ray = fit_ray_model(sweep, fo, origin);
    c.ir_ray = out.ray->model;
    c.has_ir_ray = true;
  }
  return out;
}

std::vector<MotionRun> load_motion_runs(const std::vector<std::string>& tracking,
                                        const std::vector<std::string>& onboard,
                                        const std::string& body, UpAxis up) {
  if (tracking.empty()) throw FieldError("tracking", "must name at least one run");
  if (tracking.size() != onboard.size()) {
    throw FieldError("onboard", "must name as many files as the tracking (" +
                                    std::to_string(tracking.size()) + " and " +
                                    std::to_string(onboard.size()) + "), paired in order");
  }
  std::vector<MotionRun> runs;
  for (std::size_t i = 0; i < tracking.size(); ++i) {
    MotionRun run{load_robot_track(tracking[i], body, up, TrackingCalibration{}),
                  read_onboard_log(onboard[i])};
    check_matching_logs(run.pivot_track, run.log);
    runs.push_back(std::move(run));
  }
  return runs;
}

MotionRefit refit_motion(const std::vector<MotionRun>& runs, const RobotModel& nominal,
                         const Arena& arena, Calibration base, const std::string& origin) {
  MotionRefit out{std::move(base), {}};
  Calibration& c = out.calibration;
  out.fit = fit_motion(runs, nominal, c.motor, arena.radius_m - nominal.body_radius_m,
                       MotionFitOptions{}, origin);
  c.wheels = out.fit.wheels;
  c.motor.lag_time_constant_s = out.fit.lag_time_constant_s;
  c.motor.wheel_speed_noise_steps_s = out.fit.wheel_speed_noise_steps_s;
  c.tracking = out.fit.pivot;
  return out;
}

}  // namespace foresight
