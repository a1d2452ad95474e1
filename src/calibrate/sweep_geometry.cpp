#include "calibrate/sweep_geometry.hpp"

#include <cmath>

#include "sensor/ray_circle.hpp"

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

std::vector<RayHit> shell_hits(const RayFan& fan, double distance_m, double bearing_rad,
                               double radius_m, double reflectance, double max_range_m) {
  std::vector<RayHit> hits(fan.angle_rad.size());
  const double centre_m = distance_m * std::cos(bearing_rad) + radius_m;
  for (std::size_t j = 0; j < hits.size(); ++j) {
    const double off = fan.angle_rad[j] + bearing_rad;
    const ray_circle::Hit<double> h =
        ray_circle::hit_in_ray_frame(centre_m * std::cos(off), -centre_m * std::sin(off), radius_m);
    if (!h.hit || h.distance_m > max_range_m) continue;
    hits[j] = RayHit{true, h.distance_m, h.cos_incidence, reflectance};
  }
  return hits;
}

double shell_mean_reading(const IrRayParameters& p, const RayFan& fan, double distance_m,
                          double bearing_rad, double radius_m, double reflectance,
                          double max_range_m) {
  const std::vector<RayHit> hits =
      shell_hits(fan, distance_m, bearing_rad, radius_m, reflectance, max_range_m);
  return mean_ray_reading(p, fan, hits.data());
}

}  // namespace foresight
