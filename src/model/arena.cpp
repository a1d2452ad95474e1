#include "foresight/arena.hpp"

#include <algorithm>
#include <cmath>

namespace foresight {

const std::string& Arena::surface_at(double azimuth_rad) const {
  static const std::string none;
  for (auto it = panels.rbegin(); it != panels.rend(); ++it) {
    const double a =
        it->from_rad +
        std::fmod(std::fmod(azimuth_rad - it->from_rad, 2 * M_PI) + 2 * M_PI, 2 * M_PI);
    if (a <= it->to_rad) return it->surface;
  }
  return none;
}

bool Obstacle::upright() const {
  // The frame's z axis (third column) must be vertical; for a box that also keeps its x and y
  // axes horizontal.
  const double tilt = std::hypot(rotation[0][2], rotation[1][2]);
  return tilt <= 1e-9;
}

TriangleMesh box_surface(const std::array<double, 3>& size_m) {
  TriangleMesh m;
  m.source = "box";
  const double hx = size_m[0] / 2, hy = size_m[1] / 2, hz = size_m[2] / 2;
  for (int k = 0; k < 8; ++k)
    m.vertices_m.push_back({(k & 1) ? hx : -hx, (k & 2) ? hy : -hy, (k & 4) ? hz : -hz});
  // Two triangles per face (vertex k has x, y, z signs from its bits 0, 1, 2); each face's
  // corners go round it, and the winding is then made counter-clockwise seen from outside.
  const int faces[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
  for (const auto& f : faces) {
    for (const std::array<int, 3> t :
         {std::array<int, 3>{f[0], f[1], f[2]}, std::array<int, 3>{f[0], f[2], f[3]}}) {
      const auto& a = m.vertices_m[t[0]];
      const auto& b = m.vertices_m[t[1]];
      const auto& c = m.vertices_m[t[2]];
      const std::array<double, 3> u{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
      const std::array<double, 3> v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      const std::array<double, 3> n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                                    u[0] * v[1] - u[1] * v[0]};
      const bool outward =
          n[0] * (a[0] + b[0] + c[0]) + n[1] * (a[1] + b[1] + c[1]) + n[2] * (a[2] + b[2] + c[2]) >
          0.0;
      m.triangles.push_back(outward ? t : std::array<int, 3>{t[0], t[2], t[1]});
    }
  }
  return m;
}

TriangleMesh cylinder_surface(double radius_m, double length_m, double tolerance_m) {
  // An inscribed n-gon's sides lie radius (1 - cos(pi / n)) inside the circle.
  const double ratio = std::clamp(1.0 - tolerance_m / radius_m, -1.0, 1.0);
  const int sides = std::max(16, static_cast<int>(std::ceil(M_PI / std::acos(ratio))));
  TriangleMesh m;
  m.source = "cylinder";
  const double hz = length_m / 2;
  m.vertices_m.push_back({0.0, 0.0, -hz});
  m.vertices_m.push_back({0.0, 0.0, hz});
  for (int k = 0; k < sides; ++k) {
    const double a = 2.0 * M_PI * k / sides;
    m.vertices_m.push_back({radius_m * std::cos(a), radius_m * std::sin(a), -hz});
    m.vertices_m.push_back({radius_m * std::cos(a), radius_m * std::sin(a), hz});
  }
  for (int k = 0; k < sides; ++k) {
    const int b0 = 2 + 2 * k, t0 = b0 + 1;
    const int b1 = 2 + 2 * ((k + 1) % sides), t1 = b1 + 1;
    m.triangles.push_back({b0, b1, t1});
    m.triangles.push_back({b0, t1, t0});
    m.triangles.push_back({0, b1, b0});
    m.triangles.push_back({1, t0, t1});
  }
  return m;
}

}  // namespace foresight
