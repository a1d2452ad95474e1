#include "foresight/calibrate/ir_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "foresight/calibrate/ir_ray_fit.hpp"
#include "foresight/core/error.hpp"

namespace foresight {
namespace {

struct Accumulator {
  double sum_sq = 0.0;
  long n = 0;
  void add(double e) { sum_sq += e * e, ++n; }
  double rms() const { return n > 0 ? std::sqrt(sum_sq / double(n)) : 0.0; }
};

IrEvaluation evaluate(const std::string& name, const std::vector<SweepReading>& sweep,
                      const std::function<double(const SweepCell&)>& expected) {
  const std::vector<SweepCell> cells = sweep_cells(sweep);
  Accumulator all;
  std::array<Accumulator, kIrSensorCount> sensor;
  std::map<long, Accumulator> angle;
  std::map<std::string, Accumulator> surface;
  for (const SweepCell& c : cells) {
    const double mu = expected(c);
    const long deg = std::lround(c.angle_rad * 180.0 / M_PI);
    for (int r : c.readings) {
      const double e = r - mu;
      all.add(e);
      sensor[c.sensor].add(e);
      angle[deg].add(e);
      surface[c.surface].add(e);
    }
  }
  IrEvaluation ev;
  ev.model = name;
  ev.rms_counts = all.rms();
  ev.readings = all.n;
  for (int i = 0; i < kIrSensorCount; ++i) {
    ev.per_sensor_rms_counts[i] = sensor[i].rms();
    ev.per_sensor_noise_floor_counts[i] = sweep_noise_floor(cells, i);
  }
  for (const auto& [deg, acc] : angle) ev.per_angle_rms_counts[deg] = acc.rms();
  for (const auto& [s, acc] : surface) ev.per_surface_rms_counts[s] = acc.rms();
  std::map<std::string, std::vector<SweepCell>> by_surface;
  for (const SweepCell& c : cells) by_surface[c.surface].push_back(c);
  for (const auto& [s, its] : by_surface)
    ev.per_surface_noise_floor_counts[s] = sweep_noise_floor(its);
  ev.noise_floor_counts = sweep_noise_floor(cells);
  return ev;
}

}  // namespace

IrEvaluation evaluate_ray_model(const IrRayModel& model, int rays,
                                const std::vector<SweepReading>& sweep,
                                const std::string& sweep_file) {
  for (const SweepReading& r : sweep) {
    if (model.reflectance.count(r.surface) != 0) continue;
    std::string known;
    for (const auto& kv : model.reflectance) known += (known.empty() ? "" : ", ") + kv.first;
    const std::string what =
        "surface '" + r.surface +
        "' has no reflectance in the calibration's ir_ray section (it has: " + known + ")";
    if (r.line > 0) throw InputError::at_line(sweep_file, r.line, what);
    throw InputError::in_file(sweep_file, what);
  }
  return evaluate("ray", sweep,
                  [&](const SweepCell& c) { return expected_sweep_reading(model, rays, c); });
}

IrEvaluation evaluate_lookup_model(const IrLookupModel& model,
                                   const std::vector<SweepReading>& sweep) {
  return evaluate("lookup", sweep, [&](const SweepCell& c) {
    return std::clamp(model.sensors[c.sensor].reading_at(c.distance_m), 0.0, double(kIrMaxReading));
  });
}

}  // namespace foresight
