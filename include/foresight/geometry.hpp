#pragma once
/// \file Planar geometry of rays against the circular arena wall.

namespace foresight {

/// Distance along a ray from (px, py), direction (ux, uy) (unit length), to the circle of
/// radius `radius` centred at the origin, for a ray that starts inside or on the circle:
///     t = -b + sqrt(b^2 - c),  b = p.u,  c = |p|^2 - radius^2.
/// Returns 0 when the start lies on or outside the circle (the sensor touches the wall).
inline double ray_circle_distance(double px, double py, double ux, double uy, double radius) {
  const double c = px * px + py * py - radius * radius;
  if (c >= 0.0) return 0.0;
  const double b = px * ux + py * uy;
  // Since c < 0 the discriminant is positive; this form is stable when b > 0 (it avoids the
  // cancellation of -b + sqrt(..) for a ray heading to a nearby wall).
  const double root = __builtin_sqrt(b * b - c);
  return b > 0.0 ? -c / (b + root) : root - b;
}

}  // namespace foresight
