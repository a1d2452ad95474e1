#include "foresight/ir_ray_fit.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "foresight/error.hpp"
#include "foresight/sweep_geometry.hpp"

namespace foresight {
namespace {

// The mean parameters of one sensor, in the order of their Ceres block.
constexpr int kMeanParams = 7;
enum MeanParam { kGain, kOffset, kKnee, kFalloff, kAngle, kBeam, kMounting };

IrRayParameters with_mean(IrRayParameters p, const double* x) {
  p.gain_counts = x[kGain];
  p.offset_counts = x[kOffset];
  p.falloff_distance_m = x[kKnee];
  p.falloff_exponent = x[kFalloff];
  p.angle_exponent = x[kAngle];
  p.beam_sd_rad = x[kBeam];
  p.mounting_error_rad = x[kMounting];
  return p;
}

std::array<double, kMeanParams> mean_of(const IrRayParameters& p) {
  return {p.gain_counts,      p.offset_counts, p.falloff_distance_m, p.falloff_exponent,
          p.angle_exponent, p.beam_sd_rad,   p.mounting_error_rad};
}

double mu_of(const IrRayParameters& p, int rays, double rho, double max_range_m,
             const SweepCell& c) {
  const RayFan fan = make_ray_fan(p, rays);
  return expected_ray_reading(
      p, flat_sheet_mean_reading(p, fan, c.distance_m, c.angle_rad, rho, max_range_m));
}

// Residual of one cell's mean; the noise parameters (in `base`) and the weight are fixed.
struct CellMeanResidual {
  const SweepCell* cell;
  IrRayParameters base;
  int rays;
  double max_range_m;
  double mean;
  double inv_se;  // sqrt(n) / sigma(y)

  bool operator()(const double* x, double* r) const { return eval(x, 1.0, r); }
  bool operator()(const double* x, const double* rho, double* r) const { return eval(x, rho[0], r); }
  bool eval(const double* x, double rho, double* r) const {
    r[0] = (mean - mu_of(with_mean(base, x), rays, rho, max_range_m, *cell)) * inv_se;
    return std::isfinite(r[0]);
  }
};

// Residual of one cell's standard deviation about the noise model (floor, fraction).
struct CellNoiseResidual {
  double signal;  // y - offset, clamped at 0
  double sd;
  double dof;

  template <class T>
  bool operator()(const T* q, T* r) const {
    const T sigma = q[0] + q[1] * signal;
    r[0] = (T(sd) - sigma) / (sigma / std::sqrt(2.0 * dof));
    return true;
  }
};

struct SensorCells {
  std::vector<const SweepCell*> cells;
  bool has_reference = false;
};

// A starting point from the data: offset from the dimmest cell, gain from the face-on cells on
// the reference surface for the typical knee and exponent of a proximity sensor.
void initial_guess(const SensorCells& s, const std::string& reference, IrRayParameters& p) {
  double lowest = kIrMaxReading;
  for (const SweepCell* c : s.cells) lowest = std::min(lowest, c->mean());
  p = IrRayParameters{};
  p.offset_counts = lowest;
  std::vector<double> gains;
  for (const SweepCell* c : s.cells) {
    if (c->surface != reference || std::abs(c->angle_rad) > 1e-9 || c->clamped_count() > 0)
      continue;
    const double shape = std::pow(1.0 + c->distance_m / p.falloff_distance_m, -p.falloff_exponent);
    if (c->mean() - lowest > 20.0) gains.push_back((c->mean() - lowest) / shape);
  }
  if (!gains.empty()) {
    std::nth_element(gains.begin(), gains.begin() + long(gains.size() / 2), gains.end());
    p.gain_counts = gains[gains.size() / 2];
  }
  p.beam_sd_rad = 0.15;
  p.angle_exponent = 1.5;
}

void set_mean_bounds(ceres::Problem& problem, double* x) {
  const double lo[kMeanParams] = {0.0, -1000.0, 1e-4, 0.0, 0.0, 1e-3, -0.5};
  const double hi[kMeanParams] = {1e7, 4095.0, 1.0, 20.0, 20.0, 1.0, 0.5};
  for (int k = 0; k < kMeanParams; ++k) {
    problem.SetParameterLowerBound(x, k, lo[k]);
    problem.SetParameterUpperBound(x, k, hi[k]);
  }
}

ceres::Solver::Options solver_options(int max_iterations) {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = max_iterations;
  o.function_tolerance = 1e-10;
  o.parameter_tolerance = 1e-10;
  o.num_threads = 1;  // the same bits on every machine
  o.logging_type = ceres::SILENT;
  return o;
}

bool solved(const ceres::Solver::Summary& s) {
  return s.termination_type == ceres::CONVERGENCE || s.termination_type == ceres::NO_CONVERGENCE;
}

// Standard errors of the listed blocks (diagonal of their covariance), or false when the
// covariance is rank deficient.
bool block_standard_errors(ceres::Problem& problem, const std::vector<std::pair<double*, int>>& blocks,
                           double scale, std::vector<std::vector<double>>& out) {
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;  // pseudo-inverse: a poorly determined direction gets a large error
  co.min_reciprocal_condition_number = 1e-14;
  co.num_threads = 1;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (const auto& b : blocks) pairs.emplace_back(b.first, b.first);
  if (!cov.Compute(pairs, &problem)) return false;
  out.clear();
  for (const auto& b : blocks) {
    std::vector<double> c(std::size_t(b.second * b.second));
    cov.GetCovarianceBlock(b.first, b.first, c.data());
    std::vector<double> sd(std::size_t(b.second));
    for (int k = 0; k < b.second; ++k) sd[std::size_t(k)] = std::sqrt(std::max(0.0, c[std::size_t(k * b.second + k)]) * scale);
    out.push_back(std::move(sd));
  }
  return true;
}

}  // namespace

double expected_sweep_reading(const IrRayModel& model, int rays, const SweepCell& cell) {
  return mu_of(model.sensors[cell.sensor], rays, model.reflectance_of(cell.surface),
               model.max_range_m, cell);
}

IrRayFit fit_ray_model(const std::vector<SweepReading>& sweep, const IrRayFitOptions& o,
                       const std::string& origin) {
  const std::vector<SweepCell> cells = sweep_cells(sweep);
  std::array<SensorCells, kIrSensorCount> by_sensor;
  std::map<std::string, double> rho;  // every surface of the sweep; the reference stays 1
  for (const SweepCell& c : cells) {
    by_sensor[c.sensor].cells.push_back(&c);
    by_sensor[c.sensor].has_reference |= c.surface == o.reference_surface;
    rho[c.surface] = 1.0;
  }
  if (rho.count(o.reference_surface) == 0)
    throw InputError::in_file(origin, "no readings on the reference surface '" + o.reference_surface + "'");
  for (int i = 0; i < kIrSensorCount; ++i) {
    const std::size_t need = 2 * (kMeanParams + 2);
    if (by_sensor[i].cells.size() < need || !by_sensor[i].has_reference)
      throw InputError::in_file(
          origin, "too few points to fit the ray model of sensor " + std::to_string(i) + ": " +
                      std::to_string(by_sensor[i].cells.size()) + " cells, at least " +
                      std::to_string(need) + " needed, some on '" + o.reference_surface + "'");
  }

  IrRayFit fit;
  fit.model.max_range_m = o.max_range_m;
  std::array<std::array<double, kMeanParams>, kIrSensorCount> x;
  std::array<std::array<double, 2>, kIrSensorCount> q;
  for (int i = 0; i < kIrSensorCount; ++i) {
    initial_guess(by_sensor[i], o.reference_surface, fit.model.sensors[i]);
    x[i] = mean_of(fit.model.sensors[i]);
    q[i] = {fit.model.sensors[i].noise_floor_counts, fit.model.sensors[i].noise_fraction};
  }
  for (auto& kv : rho) kv.second = 1.0;
  fit.converged = true;
  const int passes = std::max(1, o.passes);
  std::vector<std::vector<double>> mean_se;
  std::vector<std::pair<double*, int>> mean_blocks;
  std::vector<std::string> surface_order;
  double chi2 = 0.0;
  long dof = 0;
  for (int pass = 0; pass < passes; ++pass) {
    // 1. Mean parameters with the noise model fixed.
    ceres::Problem::Options po;
    ceres::Problem problem(po);
    std::vector<CellMeanResidual> functors;
    std::vector<double*> rho_block;
    chi2 = 0.0;
    for (int i = 0; i < kIrSensorCount; ++i) {
      IrRayParameters base = fit.model.sensors[i];
      base.noise_floor_counts = q[i][0];
      base.noise_fraction = q[i][1];
      for (const SweepCell* c : by_sensor[i].cells) {
        const double y = c->mean();
        const double sigma = std::max(1.0, ray_reading_sd(base, y));
        const CellMeanResidual f{c, base, o.rays_per_sensor, o.max_range_m, y,
                                 std::sqrt(double(c->readings.size())) / sigma};
        auto* loss = new ceres::HuberLoss(o.robust_scale);
        if (c->surface == o.reference_surface) {
          problem.AddResidualBlock(
              new ceres::NumericDiffCostFunction<CellMeanResidual, ceres::CENTRAL, 1, kMeanParams>(
                  new CellMeanResidual(f)),
              loss, x[i].data());
        } else {
          problem.AddResidualBlock(
              new ceres::NumericDiffCostFunction<CellMeanResidual, ceres::CENTRAL, 1, kMeanParams, 1>(
                  new CellMeanResidual(f)),
              loss, x[i].data(), &rho[c->surface]);
        }
      }
      set_mean_bounds(problem, x[i].data());
    }
    for (auto& kv : rho)
      if (kv.first != o.reference_surface) {
        problem.SetParameterLowerBound(&kv.second, 0, 1e-3);
        problem.SetParameterUpperBound(&kv.second, 0, 10.0);
      }
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options(o.max_iterations), &problem, &summary);
    if (!solved(summary))
      throw InputError::in_file(origin, "the ray model fit failed: " + summary.message);
    fit.converged &= summary.termination_type == ceres::CONVERGENCE;

    // Plain chi^2 of the mean fit, for the reduced chi^2 and the error scale.
    dof = -long(kIrSensorCount * kMeanParams) - long(rho.size() - 1);
    for (int i = 0; i < kIrSensorCount; ++i) {
      IrRayParameters p = with_mean(fit.model.sensors[i], x[i].data());
      p.noise_floor_counts = q[i][0];
      p.noise_fraction = q[i][1];
      for (const SweepCell* c : by_sensor[i].cells) {
        const double y = c->mean();
        const double e = (y - mu_of(p, o.rays_per_sensor, rho[c->surface], o.max_range_m, *c)) *
                         std::sqrt(double(c->readings.size())) / std::max(1.0, ray_reading_sd(p, y));
        chi2 += e * e;
        ++dof;
      }
    }
    if (pass == passes - 1) {
      mean_blocks.clear();
      surface_order.clear();
      for (int i = 0; i < kIrSensorCount; ++i) mean_blocks.emplace_back(x[i].data(), kMeanParams);
      for (auto& kv : rho)
        if (kv.first != o.reference_surface) {
          mean_blocks.emplace_back(&kv.second, 1);
          surface_order.push_back(kv.first);
        }
      const double scale = std::max(1.0, dof > 0 ? chi2 / double(dof) : 1.0);
      if (!block_standard_errors(problem, mean_blocks, scale, mean_se))
        throw InputError::in_file(origin, "the ray model's parameters are not determined by this sweep");
    }

    // 2. Noise model of each sensor from the within-cell spread.
    for (int i = 0; i < kIrSensorCount; ++i) {
      ceres::Problem noise;
      int used = 0;
      for (const SweepCell* c : by_sensor[i].cells) {
        if (c->readings.size() < 3 || c->clamped_count() > 0) continue;
        const CellNoiseResidual f{std::max(0.0, c->mean() - x[i][kOffset]), c->sd(),
                                  double(c->readings.size() - 1)};
        noise.AddResidualBlock(new ceres::AutoDiffCostFunction<CellNoiseResidual, 1, 2>(
                                   new CellNoiseResidual(f)),
                               new ceres::HuberLoss(o.robust_scale), q[i].data());
        ++used;
      }
      if (used < 4)
        throw InputError::in_file(origin, "too few unsaturated repeated readings to fit the noise of sensor " +
                                              std::to_string(i));
      noise.SetParameterLowerBound(q[i].data(), 0, 1e-3);
      noise.SetParameterUpperBound(q[i].data(), 0, 1000.0);
      noise.SetParameterLowerBound(q[i].data(), 1, 0.0);
      noise.SetParameterUpperBound(q[i].data(), 1, 1.0);
      ceres::Solver::Summary ns;
      ceres::Solve(solver_options(o.max_iterations), &noise, &ns);
      if (!solved(ns)) throw InputError::in_file(origin, "the noise model fit failed: " + ns.message);
      if (pass == passes - 1) {
        std::vector<std::vector<double>> se;
        if (block_standard_errors(noise, {{q[i].data(), 2}}, 1.0, se)) {
          fit.standard_error[i].noise_floor_counts = se[0][0];
          fit.standard_error[i].noise_fraction = se[0][1];
        }
      }
    }
    for (int i = 0; i < kIrSensorCount; ++i) {
      fit.model.sensors[i] = with_mean(fit.model.sensors[i], x[i].data());
      fit.model.sensors[i].noise_floor_counts = q[i][0];
      fit.model.sensors[i].noise_fraction = q[i][1];
    }
  }

  for (int i = 0; i < kIrSensorCount; ++i) {
    IrRayParameters& se = fit.standard_error[i];
    const std::vector<double>& s = mean_se[std::size_t(i)];
    se.gain_counts = s[kGain];
    se.offset_counts = s[kOffset];
    se.falloff_distance_m = s[kKnee];
    se.falloff_exponent = s[kFalloff];
    se.angle_exponent = s[kAngle];
    se.beam_sd_rad = s[kBeam];
    se.mounting_error_rad = s[kMounting];
  }
  fit.model.reflectance = rho;
  fit.reflectance_standard_error[o.reference_surface] = 0.0;
  for (std::size_t k = 0; k < surface_order.size(); ++k)
    fit.reflectance_standard_error[surface_order[k]] = mean_se[kIrSensorCount + k][0];
  fit.model.validate(origin);

  // Residuals of every reading about the fitted expected reading.
  std::array<double, kIrSensorCount> sum_sq{};
  std::array<long, kIrSensorCount> n{};
  for (const SweepCell& c : cells) {
    const double mu = expected_sweep_reading(fit.model, o.rays_per_sensor, c);
    for (int r : c.readings) sum_sq[c.sensor] += (r - mu) * (r - mu);
    n[c.sensor] += long(c.readings.size());
  }
  double total = 0.0;
  for (int i = 0; i < kIrSensorCount; ++i) {
    fit.per_sensor_rms_counts[i] = n[i] > 0 ? std::sqrt(sum_sq[i] / double(n[i])) : 0.0;
    total += sum_sq[i];
    fit.readings += n[i];
  }
  fit.residual_rms_counts = std::sqrt(total / double(fit.readings));
  fit.noise_floor_counts = sweep_noise_floor(cells);
  fit.cells = int(cells.size());
  fit.reduced_chi2 = dof > 0 ? chi2 / double(dof) : 0.0;
  return fit;
}

}  // namespace foresight
