#include "rollout/robot_shells.hpp"

#include <cmath>
#include <string>

#include "foresight/core/error.hpp"
#include "sensor/epuck_shell.hpp"
#include "sensor/ray_circle.hpp"

namespace foresight {

namespace {
/// see_shells with the rays' horizontality known at compile time: a horizontal ray's d_h is 1
/// exactly, so that its divisions and its height's product drop out (planar motion's hot path).
template <bool kHorizontal>
std::uint64_t see_shells_of(const ShellCircles& shells, const Vec3& from_m, const Vec3* directions,
                            int count, double length_m, RayHit* hits) {
  std::uint64_t seen = 0;
  // A shell whose centre lies farther than length + radius from the rays' origin is out of
  // every ray's reach: one distance test a shell before any ray.
  const double reach_m = length_m + kEpuckShellRadiusM;
  for (int c = 0; c < shells.count; ++c) {
    const double dx = shells.x_m[c] - from_m[0], dy = shells.y_m[c] - from_m[1];
    if (!(dx * dx + dy * dy <= reach_m * reach_m)) continue;
    for (int j = 0; j < count; ++j) {
      const Vec3& d = directions[j];
      const double d_h = kHorizontal ? 1.0 : std::hypot(d[0], d[1]);
      if (!kHorizontal && !(d_h > 1e-9)) continue;  // a vertical ray runs along the shells
      const ray_circle::Hit<double> h =
          ray_circle::hit(from_m[0], from_m[1], d[0] / d_h, d[1] / d_h, shells.x_m[c],
                          shells.y_m[c], kEpuckShellRadiusM);
      if (!h.hit) continue;
      const double t = h.distance_m / d_h;
      const double z = kHorizontal ? from_m[2] : from_m[2] + t * d[2];
      if (t > length_m || z < 0.0 || z > shells.height_m) continue;
      if (hits[j].hit && !(t < hits[j].distance_m)) continue;
      hits[j] = {true, t, d_h * h.cos_incidence, shells.reflectance};
      seen |= std::uint64_t(1) << j;
    }
  }
  return seen;
}
}  // namespace

std::uint64_t see_shells(const ShellCircles& shells, const Vec3& from_m, const Vec3* directions,
                         int count, double length_m, bool horizontal, RayHit* hits) {
  return horizontal ? see_shells_of<true>(shells, from_m, directions, count, length_m, hits)
                    : see_shells_of<false>(shells, from_m, directions, count, length_m, hits);
}

double shell_reflectance(const Calibration& calibration, SensorModel sensor) {
  const std::map<std::string, double>& reflectance = calibration.ir_ray.reflectance;
  const auto shell = reflectance.find(kEpuckShellSurface);
  const bool lookup = sensor == SensorModel::lookup;
  const auto table = reflectance.find(calibration.ir_lookup.surface);
  const bool has_shell = calibration.has_ir_ray && shell != reflectance.end();
  if (has_shell && !lookup) return shell->second;
  if (has_shell && table != reflectance.end() && table->second > 0.0)
    return shell->second / table->second;
  throw InputError::in_file(
      calibration.source,
      std::string("surface '") + kEpuckShellSurface +
          "' (another robot's shell, which a swarm's sensors see) has no reflectance in "
          "ir_ray.reflectance" +
          (lookup ? " (nor '" + calibration.ir_lookup.surface + "', the lookup table's surface)"
                  : std::string()) +
          " (fit it with `foresight calibrate ir` on a shell sweep)");
}

}  // namespace foresight
