#pragma once
// Where a ray meets a vertical cylinder seen from outside (another robot's shell, a round
// obstacle): in the floor plane, a ray from point o with unit direction u and a circle of centre
// c and radius r. With the centre relative to the ray, along = u . (c - o) and
// across = u x (c - o) (its perpendicular offset, CCW positive), the ray meets the circle iff
// |across| < r and the nearer crossing lies ahead, at
//     t = along - sqrt(r^2 - across^2)   (t >= 0),
// and the outward normal there, (o + t u - c) / r, makes with the reversed ray the incidence
// angle alpha with
//     cos(alpha) = sqrt(r^2 - across^2) / r.
// A ray that starts inside the circle, grazes it (|across| >= r) or points away (t < 0) misses.
// The range limit is the caller's (as for the flat sheet of calibrate/sweep_geometry.hpp).
// A template, so that the calibration evaluates it with doubles (or Ceres' Jets) and the
// simulators with doubles: one geometry for both. Internal to the library.
#include <cmath>

namespace foresight::ray_circle {

/// What a ray saw of the circle: whether it hit, the distance along the ray to the hit point
/// (metres, the unit of the inputs) and the cosine of the incidence angle, in (0, 1].
template <class T>
struct Hit {
  bool hit = false;
  T distance_m = T(0.0);
  T cos_incidence = T(1.0);
};

/// The hit of a ray on a circle of radius `radius_m` (> 0) whose centre lies `along_m` ahead of
/// the ray's origin and `across_m` to its left (the ray's own frame: see above).
template <class T>
Hit<T> hit_in_ray_frame(const T& along_m, const T& across_m, const T& radius_m) {
  using std::sqrt;
  Hit<T> h;
  const T inside = radius_m * radius_m - across_m * across_m;
  if (!(inside > T(0.0))) return h;
  const T half_chord = sqrt(inside);
  const T t = along_m - half_chord;
  if (!(t >= T(0.0))) return h;
  h.hit = true;
  h.distance_m = t;
  h.cos_incidence = half_chord / radius_m;
  return h;
}

/// The hit of the ray from (`origin_x_m`, `origin_y_m`) along the unit vector
/// (`direction_x`, `direction_y`) on the circle of centre (`centre_x_m`, `centre_y_m`) and radius
/// `radius_m` (> 0), all in one floor frame.
template <class T>
Hit<T> hit(const T& origin_x_m, const T& origin_y_m, const T& direction_x, const T& direction_y,
           const T& centre_x_m, const T& centre_y_m, const T& radius_m) {
  const T cx = centre_x_m - origin_x_m, cy = centre_y_m - origin_y_m;
  return hit_in_ray_frame(T(direction_x * cx + direction_y * cy),
                          T(direction_x * cy - direction_y * cx), radius_m);
}

}  // namespace foresight::ray_circle
