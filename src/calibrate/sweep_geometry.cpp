#include "calibrate/sweep_geometry.hpp"

#include <cmath>

namespace foresight {

std::vector<RayHit> flat_sheet_hits(const RayFan& fan, double distance_m, double sheet_angle_rad,
                                    double reflectance, double max_range_m) {
  std::vector<RayHit> hits(fan.angle_rad.size());
  const double normal_distance_m = distance_m * std::cos(sheet_angle_rad);
  for (std::size_t j = 0; j < hits.size(); ++j) {
    const double cos_incidence = std::cos(fan.angle_rad[j] - sheet_angle_rad);
    if (!(cos_incidence > 0.0)) continue;
    const double t = normal_distance_m / cos_incidence;
    if (t > max_range_m) continue;
    hits[j] = RayHit{true, t, cos_incidence, reflectance};
  }
  return hits;
}

std::vector<RayHit> flat_sheet_hits(const IrRayParameters& /*p*/, const RayFan& fan,
                                    double distance_m, double sheet_angle_rad, double reflectance,
                                    double max_range_m) {
  return flat_sheet_hits(fan, distance_m, sheet_angle_rad, reflectance, max_range_m);
}

double flat_sheet_mean_reading(const IrRayParameters& p, const RayFan& fan, double distance_m,
                               double sheet_angle_rad, double reflectance, double max_range_m) {
  const std::vector<RayHit> hits =
      flat_sheet_hits(fan, distance_m, sheet_angle_rad, reflectance, max_range_m);
  return mean_ray_reading(p, fan, hits.data());
}

}  // namespace foresight
