#include "foresight/ir_ray_fit.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "foresight/fidelity.hpp"
#include "foresight/ir_evaluation.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

TEST(IrRayFit, Explore) {
  const auto sweep = read_sweep(test::repo_path("data/sample/ir_sweep.csv"));
  IrRayFitOptions o;
  o.rays_per_sensor = fidelity_preset("raycast").rays_per_sensor;
  const auto t0 = std::chrono::steady_clock::now();
  const IrRayFit f = fit_ray_model(split_sweep(sweep, SweepSplit::repeats, 0), o, "sweep");
  std::printf("time %.2f s converged %d chi2 %.3f rms %.2f floor %.2f\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              f.converged, f.reduced_chi2, f.residual_rms_counts, f.noise_floor_counts);
  for (int i = 0; i < 8; ++i) {
    const auto& p = f.model.sensors[i];
    const auto& s = f.standard_error[i];
    std::printf("s%d g %.0f(%.0f) off %.1f(%.1f) c %.4f(%.4f) p %.3f(%.3f) k %.3f(%.3f) s %.3f(%.3f) d %.3f(%.3f) nf %.2f(%.2f) fr %.4f(%.4f) rms %.1f\n",
                i, p.gain_counts, s.gain_counts, p.offset_counts, s.offset_counts, p.falloff_distance_m, s.falloff_distance_m,
                p.falloff_exponent, s.falloff_exponent, p.angle_exponent, s.angle_exponent, p.beam_sd_rad, s.beam_sd_rad,
                p.mounting_error_rad, s.mounting_error_rad, p.noise_floor_counts, s.noise_floor_counts, p.noise_fraction, s.noise_fraction,
                f.per_sensor_rms_counts[i]);
  }
  for (auto& [k, v] : f.model.reflectance) std::printf("rho %s %.4f\n", k.c_str(), v);
  const IrEvaluation ev = evaluate_ray_model(f.model, o.rays_per_sensor, split_sweep(sweep, SweepSplit::repeats, 1));
  std::printf("CV repeats: rms %.2f floor %.2f ratio %.3f\n", ev.rms_counts, ev.noise_floor_counts, ev.rms_counts / ev.noise_floor_counts);
  for (int i = 0; i < 8; ++i) std::printf("  s%d %.2f / %.2f\n", i, ev.per_sensor_rms_counts[i], ev.per_sensor_noise_floor_counts[i]);
  for (auto& [a, v] : ev.per_angle_rms_counts) std::printf("  angle %ld %.2f\n", a, v);
  for (auto& [a, v] : ev.per_surface_rms_counts) std::printf("  surf %s %.2f\n", a.c_str(), v);
}

}  // namespace
}  // namespace foresight
