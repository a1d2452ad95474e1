#include "rollout/planar_scenery.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace foresight {

namespace {

/// The cut of triangle t of `mesh` by the plane z = `z_m`, if it is a segment of non-zero
/// length (a triangle that only touches the plane, or lies in it, is none).
bool cut(const TriangleMesh& mesh, const std::array<int, 3>& t, double z_m, double reflectance,
         PlanarScenery::Segment& out) {
  const auto& v = mesh.vertices_m;
  const std::array<double, 3>* p[3] = {&v[t[0]], &v[t[1]], &v[t[2]]};
  double s[3];
  for (int k = 0; k < 3; ++k) s[k] = (*p[k])[2] - z_m;
  double x[4], y[4];
  int n = 0;
  for (int k = 0; k < 3; ++k) {
    if (s[k] == 0.0) {
      x[n] = (*p[k])[0];
      y[n++] = (*p[k])[1];
    }
  }
  for (int k = 0; k < 3; ++k) {
    const int j = (k + 1) % 3;
    if ((s[k] < 0.0 && s[j] > 0.0) || (s[k] > 0.0 && s[j] < 0.0)) {
      const double f = s[k] / (s[k] - s[j]);
      x[n] = (*p[k])[0] + f * ((*p[j])[0] - (*p[k])[0]);
      y[n++] = (*p[k])[1] + f * ((*p[j])[1] - (*p[k])[1]);
    }
  }
  if (n != 2 || (x[0] == x[1] && y[0] == y[1])) return false;
  // The triangle's unit normal, as Bullet's ray test computes it.
  const double ux = (*p[1])[0] - (*p[0])[0], uy = (*p[1])[1] - (*p[0])[1],
               uz = (*p[1])[2] - (*p[0])[2];
  const double wx = (*p[2])[0] - (*p[0])[0], wy = (*p[2])[1] - (*p[0])[1],
               wz = (*p[2])[2] - (*p[0])[2];
  const double nx = uy * wz - uz * wy, ny = uz * wx - ux * wz, nz = ux * wy - uy * wx;
  const double length = std::sqrt(nx * nx + ny * ny + nz * nz);
  if (!(length > 0.0)) return false;
  out = {x[0], y[0], x[1] - x[0], y[1] - y[0], nx / length, ny / length, reflectance};
  return true;
}

/// The pseudo-azimuth of azimuth `a_rad`.
double pseudo_of(double a_rad) { return pseudo_azimuth(std::cos(a_rad), std::sin(a_rad)); }

}  // namespace

PlanarScenery::PlanarScenery(const Arena& arena, const IrRayModel* ray_model,
                             const std::string& calibration_source,
                             const std::vector<double>& heights_m)
    : radius_m_(arena.radius_m) {
  for (const WallPanel& p : arena.panels) {
    const double rho = surface_reflectance(ray_model, p.surface, "wall '" + p.surface + "'",
                                           arena.source, calibration_source);
    const double from = pseudo_of(p.from_rad);
    const double to = pseudo_of(p.to_rad);
    const double span = to - from + (to < from ? 4.0 : 0.0);
    panels_.push_back({from, span, p.to_rad - p.from_rad >= 2 * M_PI, rho});
  }
  for (double z : heights_m) {
    if (std::any_of(slices_.begin(), slices_.end(), [z](const Slice& s) { return s.z_m == z; }))
      continue;
    Slice slice;
    slice.z_m = z;
    slice.wall = z >= 0.0 && z <= arena.wall_height_m;
    for (const Obstacle& o : arena.obstacles) {
      const double rho = surface_reflectance(ray_model, o.surface, "obstacle '" + o.name + "'",
                                             arena.source, calibration_source);
      Slice::Bound bound{static_cast<int>(slice.segments.size()), 0, 0.0, 0.0, 0.0};
      for (const auto& t : o.mesh.triangles) {
        Segment s;
        if (cut(o.mesh, t, z, rho, s)) slice.segments.push_back(s);
      }
      bound.count = static_cast<int>(slice.segments.size()) - bound.first;
      if (bound.count == 0) continue;
      double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
      for (int k = bound.first; k < bound.first + bound.count; ++k) {
        const Segment& s = slice.segments[k];
        x_lo = std::min({x_lo, s.ax_m, s.ax_m + s.ex_m});
        x_hi = std::max({x_hi, s.ax_m, s.ax_m + s.ex_m});
        y_lo = std::min({y_lo, s.ay_m, s.ay_m + s.ey_m});
        y_hi = std::max({y_hi, s.ay_m, s.ay_m + s.ey_m});
      }
      bound.cx_m = 0.5 * (x_lo + x_hi);
      bound.cy_m = 0.5 * (y_lo + y_hi);
      bound.radius_m = 0.5 * std::hypot(x_hi - x_lo, y_hi - y_lo) * (1.0 + 1e-9) + 1e-12;
      slice.bounds.push_back(bound);
    }
    slices_.push_back(std::move(slice));
  }
}

const PlanarScenery::Slice& PlanarScenery::slice_at(double z_m) const {
  for (const Slice& s : slices_)
    if (s.z_m == z_m) return s;
  throw std::logic_error("planar scenery: a ray from a height it was not cut at");
}

double PlanarScenery::wall_reflectance(double x_m, double y_m) const {
  const double a = pseudo_azimuth(x_m, y_m);
  for (auto it = panels_.rbegin(); it != panels_.rend(); ++it) {
    const double into = a - it->from + (a < it->from ? 4.0 : 0.0);
    if (it->full || into <= it->span) return it->reflectance;
  }
  return 1.0;  // not reached: the kinematic models' wall covers every azimuth
}

bool PlanarScenery::wall_hit(double px_m, double py_m, double dx, double dy, double c_m2,
                             double length_m, RayHit& hit) const {
  // Where p + t d leaves the circle, |p + t d|^2 = R^2 (c = |p|^2 - R^2): the larger root.
  const double b = px_m * dx + py_m * dy;
  const double t = -b + std::sqrt(b * b - c_m2);
  if (!(t > 0.0 && t < length_m)) return false;  // as Bullet's: a hit lies before the end
  const double hx = px_m + t * dx, hy = py_m + t * dy;
  hit.hit = true;
  hit.distance_m = t;
  hit.cos_incidence = std::min(1.0, std::abs(hx * dx + hy * dy) / radius_m_);
  hit.reflectance = wall_reflectance(hx, hy);
  return true;
}

void PlanarScenery::obstacle_hit(const Slice& slice, double px_m, double py_m, double dx, double dy,
                                 double length_m, RayHit& hit) {
  double best_m = hit.hit ? hit.distance_m : length_m;
  for (const Slice::Bound& o : slice.bounds) {
    const double wx = o.cx_m - px_m, wy = o.cy_m - py_m;
    const double along = std::clamp(wx * dx + wy * dy, 0.0, length_m);
    const double cx = wx - along * dx, cy = wy - along * dy;
    if (cx * cx + cy * cy > o.radius_m * o.radius_m) continue;
    for (int k = o.first; k < o.first + o.count; ++k) {
      const Segment& s = slice.segments[k];
      const double denom = dx * s.ey_m - dy * s.ex_m;
      if (denom == 0.0) continue;  // parallel
      const double sx = s.ax_m - px_m, sy = s.ay_m - py_m;
      const double t = (sx * s.ey_m - sy * s.ex_m) / denom;
      if (!(t > 0.0 && t < best_m)) continue;
      const double u = (sx * dy - sy * dx) / denom;
      if (!(u >= 0.0 && u <= 1.0)) continue;
      best_m = t;
      hit.hit = true;
      hit.distance_m = t;
      hit.cos_incidence = std::min(1.0, std::abs(s.nx * dx + s.ny * dy));
      hit.reflectance = s.reflectance;
    }
  }
}

RayHit PlanarScenery::cast(const Vec3& from_m, const Vec3& direction, double length_m,
                           bool walls_only) const {
  if (direction[2] != 0.0) throw std::logic_error("planar scenery: a ray that is not horizontal");
  const Slice& slice = slice_at(from_m[2]);
  const double px = from_m[0], py = from_m[1];
  RayHit hit;
  if (slice.wall) {
    wall_hit(px, py, direction[0], direction[1], px * px + py * py - radius_m_ * radius_m_,
             length_m, hit);
  }
  if (!walls_only) obstacle_hit(slice, px, py, direction[0], direction[1], length_m, hit);
  return hit;
}

void PlanarScenery::cast_fan(const Vec3& from_m, const Vec3* directions, int count, double length_m,
                             RayHit* hits) const {
  const Slice& slice = slice_at(from_m[2]);
  const double px = from_m[0], py = from_m[1];
  // Each ray as cast() casts it, with what the fan shares once: |p|^2 - R^2, and whether any
  // obstacle's bounding circle is within its reach.
  const double c = px * px + py * py - radius_m_ * radius_m_;
  bool obstacles = false;
  for (std::size_t k = 0; k < slice.bounds.size() && !obstacles; ++k) {
    const Slice::Bound& o = slice.bounds[k];
    const double dx = px - o.cx_m, dy = py - o.cy_m, r = length_m + o.radius_m;
    obstacles = dx * dx + dy * dy <= r * r;
  }
  for (int j = 0; j < count; ++j) {
    const Vec3& d = directions[j];
    if (d[2] != 0.0) throw std::logic_error("planar scenery: a ray that is not horizontal");
    RayHit hit;
    if (slice.wall) wall_hit(px, py, d[0], d[1], c, length_m, hit);
    if (obstacles) obstacle_hit(slice, px, py, d[0], d[1], length_m, hit);
    hits[j] = hit;
  }
}

}  // namespace foresight
