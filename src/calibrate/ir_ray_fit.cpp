#include "foresight/calibrate/ir_ray_fit.hpp"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>

#include "calibrate/sweep_geometry.hpp"
#include "foresight/core/error.hpp"
#include "sensor/ir_ray_equation.hpp"

namespace foresight {
namespace {

// The mean parameters of one sensor, in the order of their Ceres block (the first nine of
// kIrRayFields). The gain and the knee
// are solved for as logarithms: the falloff makes gain, knee and exponent trade against each
// other along a curved valley that is nearly straight in these coordinates.
constexpr int kMeanParams = 9;
enum MeanParam { kGain, kOffset, kKnee, kFalloff, kShape, kAngle, kKneeAngle, kBeam, kMounting };

/// Whether mean parameter k is solved for as its logarithm.
bool logarithmic(int k) { return k == kGain || k == kKnee; }

IrRayParameters with_mean(IrRayParameters p, const double* x) {
  for (int k = 0; k < kMeanParams; ++k)
    p.*kIrRayFields[k].member = logarithmic(k) ? std::exp(x[k]) : x[k];
  return p;
}

std::array<double, kMeanParams> mean_of(const IrRayParameters& p) {
  std::array<double, kMeanParams> x{};
  for (int k = 0; k < kMeanParams; ++k) {
    const double v = p.*kIrRayFields[k].member;
    x[k] = logarithmic(k) ? std::log(v) : v;
  }
  return x;
}

// Standard errors of the parameters `p` from those of the block `s` (first order for the logs).
void set_standard_errors(IrRayParameters& se, const IrRayParameters& p,
                         const std::vector<double>& s) {
  for (int k = 0; k < kMeanParams; ++k) {
    double IrRayParameters::*const member = kIrRayFields[k].member;
    se.*member = logarithmic(k) ? p.*member * s[k] : s[k];
  }
}

double mu_of(const IrRayParameters& p, int rays, double rho, double max_range_m,
             const SweepCell& c) {
  const RayFan fan = make_ray_fan(p, rays);
  if (is_shell_surface(c.surface))
    return expected_ray_reading(p, shell_mean_reading(p, fan, c.distance_m, c.angle_rad,
                                                      kEpuckShellRadiusM, rho, max_range_m));
  return expected_ray_reading(
      p, flat_sheet_mean_reading(p, fan, c.distance_m, c.angle_rad, rho, max_range_m));
}

// The fan's ray angles in units of the beam width, and their weights: for a given ray count the
// weights do not depend on the width (make_ray_fan).
struct FanShape {
  std::vector<double> unit_angle;
  std::vector<double> weight;
};

FanShape fan_shape(int rays) {
  IrRayParameters unit;
  unit.beam_sd_rad = 1.0;
  unit.mounting_error_rad = 0.0;
  const RayFan fan = make_ray_fan(unit, rays);
  return {fan.angle_rad, fan.weight};
}

// Residual of one cell's mean, differentiated automatically: the sweep geometry
// (sweep_geometry.hpp), the signal of ir_ray_equation.hpp and expected_ray_reading, with the
// noise parameters and the weight held fixed.
struct CellMeanResidual {
  const FanShape* fan;
  double distance_m, angle_rad, max_range_m;
  double noise_floor, noise_fraction;
  double mean;
  double inv_se;  // sqrt(n) / sigma(y)

  template <class T>
  T expected(const T* x, const T& rho) const {
    using std::cos;
    using std::erfc;
    using std::exp;
    using std::sqrt;
    T sum(0.0);
    const double normal_distance_m = distance_m * std::cos(angle_rad);
    for (std::size_t j = 0; j < fan->weight.size(); ++j) {
      const T cos_incidence = cos(x[kBeam] * fan->unit_angle[j] + x[kMounting] - angle_rad);
      if (!(cos_incidence > T(0.0))) continue;
      const T t = normal_distance_m / cos_incidence;
      if (t > T(max_range_m)) continue;
      sum += fan->weight[j] * ir_ray::signal(t, cos_incidence, x[kKnee], x[kFalloff], x[kShape],
                                             x[kAngle], x[kKneeAngle]);
    }
    const T signal = exp(x[kGain]) * rho * sum;
    const T r = x[kOffset] + signal;
    const T sd = noise_floor + noise_fraction * (signal > T(0.0) ? signal : T(0.0));
    const auto excess = [&](const T& m) {
      const T z = m / sd;
      return m * 0.5 * erfc(-z / std::sqrt(2.0)) + sd * exp(-0.5 * z * z) / std::sqrt(2.0 * M_PI);
    };
    return excess(r) - excess(r - T(double(kIrMaxReading)));
  }
  template <class T>
  bool operator()(const T* x, T* r) const {
    r[0] = (T(mean) - expected(x, T(1.0))) * inv_se;
    return true;
  }
  template <class T>
  bool operator()(const T* x, const T* rho, T* r) const {
    r[0] = (T(mean) - expected(x, rho[0])) * inv_se;
    return true;
  }
};

// Residual of one cell's standard deviation about the noise model (floor, fraction): the
// sample standard deviation of n normal readings has mean c4(n) sigma and standard error about
// sigma / sqrt(2 (n - 1)); the scale uses the previous estimate of sigma (held fixed, so that
// the fit cannot shrink its residuals by inflating sigma).
struct CellNoiseResidual {
  double signal;  // y - offset, clamped at 0
  double sd;
  double c4;
  double inv_scale;

  template <class T>
  bool operator()(const T* q, T* r) const {
    r[0] = (T(sd) - c4 * (q[0] + q[1] * signal)) * inv_scale;
    return true;
  }
};

// c4(n) = sqrt(2 / (n - 1)) Gamma(n / 2) / Gamma((n - 1) / 2).
double c4(std::size_t n) {
  const double m = double(n);
  return std::sqrt(2.0 / (m - 1.0)) * std::exp(std::lgamma(m / 2.0) - std::lgamma((m - 1.0) / 2.0));
}

struct SensorCells {
  std::vector<const SweepCell*> cells;
  bool has_reference = false;
};

// A starting point: offset from the dimmest cell; the shape of a typical proximity sensor
// (a gradual knee of about 15 mm, d^-4 beyond it, Lambertian, knee shrinking as cos, a beam of
// about 8 degrees); the gain that puts that shape through the face-on cells on the reference
// surface.
void initial_guess(const SensorCells& s, const std::string& reference, IrRayParameters& p) {
  double lowest = kIrMaxReading;
  for (const SweepCell* c : s.cells) lowest = std::min(lowest, c->mean());
  p = IrRayParameters{};
  p.offset_counts = lowest;
  p.falloff_distance_m = 0.015;
  p.falloff_exponent = 4.0;
  p.falloff_shape = 0.5;
  p.angle_exponent = 1.0;
  p.angle_knee_exponent = 1.0;
  p.beam_sd_rad = 0.14;
  std::vector<double> gains;
  for (const SweepCell* c : s.cells) {
    if (c->surface != reference || std::abs(c->angle_rad) > 1e-9 || c->clamped_count() > 0)
      continue;
    const double shape =
        ir_ray::signal(c->distance_m, 1.0, std::log(p.falloff_distance_m), p.falloff_exponent,
                       p.falloff_shape, p.angle_exponent, p.angle_knee_exponent);
    if (c->mean() - lowest > 20.0) gains.push_back((c->mean() - lowest) / shape);
  }
  if (!gains.empty()) {
    std::nth_element(gains.begin(), gains.begin() + long(gains.size() / 2), gains.end());
    p.gain_counts = gains[gains.size() / 2];
  }
}

void set_mean_bounds(ceres::Problem& problem, double* x) {
  const double lo[kMeanParams] = {0.0, -1000.0, std::log(1e-4), 0.0, 0.1, 0.0, 0.0, 1e-3, -0.5};
  const double hi[kMeanParams] = {std::log(1e7), 4095.0, 0.0, 20.0, 5.0, 10.0, 5.0, 1.0, 0.5};
  for (int k = 0; k < kMeanParams; ++k) {
    problem.SetParameterLowerBound(x, k, lo[k]);
    problem.SetParameterUpperBound(x, k, hi[k]);
  }
}

ceres::Solver::Options solver_options(int max_iterations) {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = max_iterations;
  o.function_tolerance = 1e-8;
  o.parameter_tolerance = 1e-8;
  o.num_threads = 1;  // the same bits on every machine
  o.logging_type = ceres::SILENT;
  return o;
}

bool solved(const ceres::Solver::Summary& s) {
  return s.termination_type == ceres::CONVERGENCE || s.termination_type == ceres::NO_CONVERGENCE;
}

// Standard errors of the listed blocks (the square roots of the diagonal of the covariance
// (J^T J)^-1 at the optimum, times `scale`), in block order. The Jacobian's columns are
// equilibrated first and the inverse is a pseudo-inverse, so that parameters of very different
// magnitudes (counts and metres) do not make the small ones look undetermined, and a direction
// the data does not determine gets a large error instead of a failure.
std::vector<std::vector<double>> block_standard_errors(
    ceres::Problem& problem, const std::vector<std::pair<double*, int>>& blocks, double scale) {
  ceres::Problem::EvaluateOptions eo;
  for (const auto& b : blocks) eo.parameter_blocks.push_back(b.first);
  eo.num_threads = 1;
  double cost = 0.0;
  ceres::CRSMatrix jac;
  problem.Evaluate(eo, &cost, nullptr, nullptr, &jac);
  const int cols = jac.num_cols;
  Eigen::MatrixXd jtj = Eigen::MatrixXd::Zero(cols, cols);
  for (int row = 0; row < jac.num_rows; ++row) {
    const int begin = jac.rows[std::size_t(row)], end = jac.rows[std::size_t(row) + 1];
    for (int a = begin; a < end; ++a)
      for (int b = begin; b < end; ++b)
        jtj(jac.cols[std::size_t(a)], jac.cols[std::size_t(b)]) +=
            jac.values[std::size_t(a)] * jac.values[std::size_t(b)];
  }
  Eigen::VectorXd d(cols);
  for (int k = 0; k < cols; ++k) d(k) = jtj(k, k) > 0.0 ? 1.0 / std::sqrt(jtj(k, k)) : 0.0;
  const Eigen::MatrixXd scaled = d.asDiagonal() * jtj * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(scaled);
  const double largest = eig.eigenvalues().maxCoeff();
  Eigen::VectorXd inv = eig.eigenvalues();
  for (int k = 0; k < cols; ++k) inv(k) = inv(k) > largest * 1e-13 ? 1.0 / inv(k) : 0.0;
  const Eigen::MatrixXd cov =
      d.asDiagonal() * (eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose()) *
      d.asDiagonal();
  std::vector<std::vector<double>> out;
  int offset = 0;
  for (const auto& b : blocks) {
    std::vector<double> sd(std::size_t(b.second));
    for (int k = 0; k < b.second; ++k)
      sd[std::size_t(k)] = std::sqrt(std::max(0.0, cov(offset + k, offset + k)) * scale);
    out.push_back(std::move(sd));
    offset += b.second;
  }
  return out;
}

// What the alternating fit holds between its steps: each sensor's mean parameters (as mean_of
// orders them) and noise parameters (floor, fraction), and every surface's reflectance (the
// reference's stays 1).
struct RayFitState {
  std::array<std::array<double, kMeanParams>, kIrSensorCount> x;
  std::array<std::array<double, 2>, kIrSensorCount> q;
  std::map<std::string, double> rho;
};

// The cells of each sensor, and every surface of the sweep in `rho` at 1. Throws InputError
// naming `origin` when the reference surface has no readings or a sensor has too few cells.
void group_cells(const std::vector<SweepCell>& cells, const IrRayFitOptions& o,
                 const std::string& origin, std::array<SensorCells, kIrSensorCount>& by_sensor,
                 std::map<std::string, double>& rho) {
  for (const SweepCell& c : cells) {
    by_sensor[c.sensor].cells.push_back(&c);
    by_sensor[c.sensor].has_reference |= c.surface == o.reference_surface;
    rho[c.surface] = 1.0;
  }
  if (rho.count(o.reference_surface) == 0)
    throw InputError::in_file(origin,
                              "no readings on the reference surface '" + o.reference_surface + "'");
  for (int i = 0; i < kIrSensorCount; ++i) {
    const std::size_t need = 2 * (kMeanParams + 2);
    if (by_sensor[i].cells.size() < need || !by_sensor[i].has_reference)
      throw InputError::in_file(
          origin, "too few points to fit the ray model of sensor " + std::to_string(i) + ": " +
                      std::to_string(by_sensor[i].cells.size()) + " cells, at least " +
                      std::to_string(need) + " needed, some on '" + o.reference_surface + "'");
  }
}

// Step 1's problem: every cell's mean residual (weighted by the noise model `s.q`) on the
// sensor's mean block and, off the reference surface, the surface's reflectance; and the
// blocks' bounds.
void add_mean_residuals(ceres::Problem& problem,
                        const std::array<SensorCells, kIrSensorCount>& by_sensor,
                        const IrRayModel& model, const FanShape& fan, const IrRayFitOptions& o,
                        RayFitState& s) {
  for (int i = 0; i < kIrSensorCount; ++i) {
    IrRayParameters base = model.sensors[i];
    base.noise_floor_counts = s.q[i][0];
    base.noise_fraction = s.q[i][1];
    for (const SweepCell* c : by_sensor[i].cells) {
      const double y = c->mean();
      const double sigma = std::max(1.0, ray_reading_sd(base, y));
      const CellMeanResidual f{&fan,
                               c->distance_m,
                               c->angle_rad,
                               o.max_range_m,
                               s.q[i][0],
                               s.q[i][1],
                               y,
                               std::sqrt(double(c->readings.size())) / sigma};
      auto* loss = new ceres::HuberLoss(o.robust_scale);
      if (c->surface == o.reference_surface) {
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CellMeanResidual, 1, kMeanParams>(
                                     new CellMeanResidual(f)),
                                 loss, s.x[i].data());
      } else {
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<CellMeanResidual, 1, kMeanParams, 1>(
                new CellMeanResidual(f)),
            loss, s.x[i].data(), &s.rho[c->surface]);
      }
    }
    set_mean_bounds(problem, s.x[i].data());
  }
  for (auto& kv : s.rho)
    if (kv.first != o.reference_surface) {
      problem.SetParameterLowerBound(&kv.second, 0, 1e-3);
      problem.SetParameterUpperBound(&kv.second, 0, 10.0);
    }
}

// The plain chi^2 of the mean fit (no robust loss) and its degrees of freedom, for the reduced
// chi^2 and the error scale.
std::pair<double, long> mean_chi2(const std::array<SensorCells, kIrSensorCount>& by_sensor,
                                  const IrRayModel& model, const IrRayFitOptions& o,
                                  RayFitState& s) {
  double chi2 = 0.0;
  long dof = -long(kIrSensorCount * kMeanParams) - long(s.rho.size() - 1);
  for (int i = 0; i < kIrSensorCount; ++i) {
    IrRayParameters p = with_mean(model.sensors[i], s.x[i].data());
    p.noise_floor_counts = s.q[i][0];
    p.noise_fraction = s.q[i][1];
    for (const SweepCell* c : by_sensor[i].cells) {
      const double y = c->mean();
      const double e = (y - mu_of(p, o.rays_per_sensor, s.rho[c->surface], o.max_range_m, *c)) *
                       std::sqrt(double(c->readings.size())) / std::max(1.0, ray_reading_sd(p, y));
      chi2 += e * e;
      ++dof;
    }
  }
  return {chi2, dof};
}

// The standard errors of step 1's blocks (each sensor's mean block, then the reflectances off
// the reference surface, whose names go to `surface_order`), scaled by the reduced chi^2 when
// it is above 1.
std::vector<std::vector<double>> mean_standard_errors(ceres::Problem& problem,
                                                      const IrRayFitOptions& o, double chi2,
                                                      long dof, RayFitState& s,
                                                      std::vector<std::string>& surface_order) {
  std::vector<std::pair<double*, int>> mean_blocks;
  surface_order.clear();
  for (int i = 0; i < kIrSensorCount; ++i) mean_blocks.emplace_back(s.x[i].data(), kMeanParams);
  for (auto& kv : s.rho)
    if (kv.first != o.reference_surface) {
      mean_blocks.emplace_back(&kv.second, 1);
      surface_order.push_back(kv.first);
    }
  const double scale = std::max(1.0, dof > 0 ? chi2 / double(dof) : 1.0);
  return block_standard_errors(problem, mean_blocks, scale);
}

// Step 2 for sensor `sensor`: its noise model `q` (floor, fraction) from the within-cell spread
// about the offset `offset_counts`, over three rounds in which the residual scales follow the
// estimate; on the last pass (`standard_error` not null) the two standard errors.
void fit_noise(const SensorCells& cells, int sensor, double offset_counts, const IrRayFitOptions& o,
               const std::string& origin, std::array<double, 2>& q,
               IrRayParameters* standard_error) {
  for (int round = 0; round < 3; ++round) {
    const std::array<double, 2> previous = q;
    ceres::Problem noise;
    int used = 0;
    for (const SweepCell* c : cells.cells) {
      if (c->readings.size() < 3 || c->clamped_count() > 0) continue;
      const double signal = std::max(0.0, c->mean() - offset_counts);
      const double sigma = std::max(0.5, previous[0] + previous[1] * signal);
      const double n = double(c->readings.size());
      const CellNoiseResidual f{signal, c->sd(), c4(c->readings.size()),
                                std::sqrt(2.0 * (n - 1.0)) / sigma};
      noise.AddResidualBlock(
          new ceres::AutoDiffCostFunction<CellNoiseResidual, 1, 2>(new CellNoiseResidual(f)),
          new ceres::HuberLoss(o.robust_scale), q.data());
      ++used;
    }
    if (used < 4)
      throw InputError::in_file(origin, "too few points to fit the noise of sensor " +
                                            std::to_string(sensor) + ": " + std::to_string(used) +
                                            " unsaturated cells of 3 or more readings");
    noise.SetParameterLowerBound(q.data(), 0, 1e-3);
    noise.SetParameterUpperBound(q.data(), 0, 1000.0);
    noise.SetParameterLowerBound(q.data(), 1, 0.0);
    noise.SetParameterUpperBound(q.data(), 1, 1.0);
    ceres::Solver::Summary ns;
    ceres::Solve(solver_options(o.max_iterations), &noise, &ns);
    if (!solved(ns)) throw InputError::in_file(origin, "the noise model fit failed: " + ns.message);
    if (standard_error != nullptr && round == 2) {
      const auto se = block_standard_errors(noise, {{q.data(), 2}}, 1.0);
      standard_error->noise_floor_counts = se[0][0];
      standard_error->noise_fraction = se[0][1];
    }
  }
}

// Step 3's residual of one shell cell's mean: the sensor's parameters fixed, its signal against
// the shell at reflectance 1 (`unit_signal`, counts above the offset) scaled by the reflectance.
struct ShellCellResidual {
  IrRayParameters p;
  double unit_signal;
  double mean;
  double inv_se;  // sqrt(n) / sigma(y)

  double expected(double rho) const {
    return expected_ray_reading(p, p.offset_counts + rho * unit_signal);
  }
  bool operator()(const double* rho, double* r) const {
    r[0] = (mean - expected(rho[0])) * inv_se;
    return true;
  }
};

// Step 3: the shell's reflectance, its standard error and reduced chi^2 into `fit`.
void fit_shell(const std::vector<SweepCell>& shell, const IrRayFitOptions& o,
               const std::string& origin, IrRayFit& fit) {
  if (shell.size() < 2)
    throw InputError::in_file(
        origin, "too few points to fit the reflectance of '" + std::string(kEpuckShellSurface) +
                    "': " + std::to_string(shell.size()) + " cell, at least 2");
  std::vector<ShellCellResidual> terms;
  for (const SweepCell& c : shell) {
    const IrRayParameters& p = fit.model.sensors[c.sensor];
    const double y = c.mean();
    const double unit = shell_mean_reading(p, make_ray_fan(p, o.rays_per_sensor), c.distance_m,
                                           c.angle_rad, kEpuckShellRadiusM, 1.0, o.max_range_m) -
                        p.offset_counts;
    terms.push_back(
        {p, unit, y, std::sqrt(double(c.readings.size())) / std::max(1.0, ray_reading_sd(p, y))});
  }
  double rho = 1.0;
  ceres::Problem problem;
  for (const ShellCellResidual& t : terms)
    problem.AddResidualBlock(
        new ceres::NumericDiffCostFunction<ShellCellResidual, ceres::CENTRAL, 1, 1>(
            new ShellCellResidual(t)),
        new ceres::HuberLoss(o.robust_scale), &rho);
  problem.SetParameterLowerBound(&rho, 0, 1e-3);
  problem.SetParameterUpperBound(&rho, 0, 10.0);
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(o.max_iterations), &problem, &summary);
  if (!solved(summary))
    throw InputError::in_file(origin, "the shell reflectance fit failed: " + summary.message);
  fit.converged &= summary.termination_type == ceres::CONVERGENCE;
  double chi2 = 0.0;
  for (const ShellCellResidual& t : terms) {
    const double e = (t.mean - t.expected(rho)) * t.inv_se;
    chi2 += e * e;
  }
  const long dof = long(terms.size()) - 1;
  fit.shell_reduced_chi2 = chi2 / double(dof);
  const auto se =
      block_standard_errors(problem, {{&rho, 1}}, std::max(1.0, fit.shell_reduced_chi2));
  fit.model.reflectance[kEpuckShellSurface] = rho;
  fit.reflectance_standard_error[kEpuckShellSurface] = se[0][0];
}

}  // namespace

double expected_sweep_reading(const IrRayModel& model, int rays, const SweepCell& cell) {
  return mu_of(model.sensors[cell.sensor], rays, model.reflectance_of(cell.surface),
               model.max_range_m, cell);
}

namespace {

// The residuals of every reading about the fitted model's expected reading: per sensor, overall,
// per surface, and the counts of cells and readings.
void set_residuals(const std::vector<SweepCell>& cells, const IrRayFitOptions& o, IrRayFit& fit) {
  std::array<double, kIrSensorCount> sum_sq{};
  std::array<long, kIrSensorCount> n{};
  std::map<std::string, std::vector<SweepCell>> by_surface;
  std::map<std::string, std::array<double, kIrSensorCount>> surface_sum_sq;
  std::map<std::string, std::array<long, kIrSensorCount>> surface_n;
  for (const SweepCell& c : cells) {
    const double mu = expected_sweep_reading(fit.model, o.rays_per_sensor, c);
    double& surface_sq = surface_sum_sq[c.surface][c.sensor];
    for (int r : c.readings) {
      sum_sq[c.sensor] += (r - mu) * (r - mu);
      surface_sq += (r - mu) * (r - mu);
    }
    n[c.sensor] += long(c.readings.size());
    surface_n[c.surface][c.sensor] += long(c.readings.size());
    by_surface[c.surface].push_back(c);
  }
  for (const auto& [surface, its_cells] : by_surface) {
    IrSurfaceResiduals& s = fit.per_surface[surface];
    double total = 0.0;
    for (int i = 0; i < kIrSensorCount; ++i) {
      const long m = surface_n[surface][i];
      s.per_sensor_rms_counts[i] = m > 0 ? std::sqrt(surface_sum_sq[surface][i] / double(m)) : 0.0;
      s.per_sensor_noise_floor_counts[i] = sweep_noise_floor(its_cells, i);
      total += surface_sum_sq[surface][i];
      s.readings += m;
    }
    s.rms_counts = std::sqrt(total / double(s.readings));
    s.noise_floor_counts = sweep_noise_floor(its_cells);
    s.cells = int(its_cells.size());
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
}

}  // namespace

// Passes of two steps: 1. the mean parameters and reflectances with the noise model fixed;
// 2. each sensor's noise model with the mean fixed. The last pass's errors are reported.
IrRayFit fit_ray_model(const std::vector<SweepReading>& sweep, const IrRayFitOptions& o,
                       const std::string& origin) {
  const std::vector<SweepCell> cells = sweep_cells(sweep);
  std::vector<SweepCell> sheets, shell;
  for (const SweepCell& c : cells) (is_shell_surface(c.surface) ? shell : sheets).push_back(c);
  std::array<SensorCells, kIrSensorCount> by_sensor;
  RayFitState s;
  group_cells(sheets, o, origin, by_sensor, s.rho);
  check_sensors_respond(sweep, origin);

  IrRayFit fit;
  fit.model.max_range_m = o.max_range_m;
  for (int i = 0; i < kIrSensorCount; ++i) {
    initial_guess(by_sensor[i], o.reference_surface, fit.model.sensors[i]);
    s.x[i] = mean_of(fit.model.sensors[i]);
    s.q[i] = {fit.model.sensors[i].noise_floor_counts, fit.model.sensors[i].noise_fraction};
  }
  fit.converged = true;
  const FanShape fan = fan_shape(o.rays_per_sensor);
  const int passes = std::max(1, o.passes);
  std::vector<std::vector<double>> mean_se;
  std::vector<std::string> surface_order;
  double chi2 = 0.0;
  long dof = 0;
  for (int pass = 0; pass < passes; ++pass) {
    const bool last = pass == passes - 1;
    ceres::Problem::Options po;
    ceres::Problem problem(po);
    add_mean_residuals(problem, by_sensor, fit.model, fan, o, s);
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options(o.max_iterations), &problem, &summary);
    if (!solved(summary))
      throw InputError::in_file(origin, "the ray model fit failed: " + summary.message);
    fit.converged &= summary.termination_type == ceres::CONVERGENCE;
    std::tie(chi2, dof) = mean_chi2(by_sensor, fit.model, o, s);
    if (last) mean_se = mean_standard_errors(problem, o, chi2, dof, s, surface_order);
    for (int i = 0; i < kIrSensorCount; ++i)
      fit_noise(by_sensor[i], i, s.x[i][kOffset], o, origin, s.q[i],
                last ? &fit.standard_error[i] : nullptr);
    for (int i = 0; i < kIrSensorCount; ++i) {
      fit.model.sensors[i] = with_mean(fit.model.sensors[i], s.x[i].data());
      fit.model.sensors[i].noise_floor_counts = s.q[i][0];
      fit.model.sensors[i].noise_fraction = s.q[i][1];
    }
  }

  for (int i = 0; i < kIrSensorCount; ++i)
    set_standard_errors(fit.standard_error[i], fit.model.sensors[i], mean_se[std::size_t(i)]);
  fit.model.reflectance = s.rho;
  fit.reflectance_standard_error[o.reference_surface] = 0.0;
  for (std::size_t k = 0; k < surface_order.size(); ++k)
    fit.reflectance_standard_error[surface_order[k]] = mean_se[kIrSensorCount + k][0];
  if (!shell.empty()) fit_shell(shell, o, origin, fit);
  fit.model.validate(origin);
  set_residuals(cells, o, fit);
  fit.reduced_chi2 = dof > 0 ? chi2 / double(dof) : 0.0;
  return fit;
}

}  // namespace foresight
