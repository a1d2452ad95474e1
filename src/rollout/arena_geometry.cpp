#include "rollout/arena_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "foresight/core/error.hpp"

namespace foresight {
namespace {

/// Distance from the origin to the segment (a, b) in the plane.
double origin_to_segment(double ax, double ay, double bx, double by) {
  const double dx = bx - ax, dy = by - ay;
  const double len2 = dx * dx + dy * dy;
  const double t = len2 > 0.0 ? std::clamp(-(ax * dx + ay * dy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(ax + t * dx, ay + t * dy);
}

/// Distance from the origin to the triangle's projection onto the floor.
double origin_to_projected_triangle(const std::array<double, 3>& a, const std::array<double, 3>& b,
                                    const std::array<double, 3>& c) {
  // Inside test by the signs of the three edge functions at the origin.
  const auto edge = [](const std::array<double, 3>& p, const std::array<double, 3>& q) {
    return p[0] * q[1] - p[1] * q[0];  // cross((p - 0), (q - 0)) ~ side of the origin
  };
  const double e0 = edge(a, b), e1 = edge(b, c), e2 = edge(c, a);
  if ((e0 > 0 && e1 > 0 && e2 > 0) || (e0 < 0 && e1 < 0 && e2 < 0)) return 0.0;
  return std::min({origin_to_segment(a[0], a[1], b[0], b[1]),
                   origin_to_segment(b[0], b[1], c[0], c[1]),
                   origin_to_segment(c[0], c[1], a[0], a[1])});
}

/// Whether the arcs [from, to] of the panels cover the whole circle (gaps up to `slack_rad`).
bool covers_circle(const Arena& arena, double slack_rad) {
  std::vector<std::pair<double, double>> arcs;
  for (const WallPanel& p : arena.panels) {
    if (p.to_rad - p.from_rad >= 2.0 * M_PI - slack_rad) return true;
    const double from = std::fmod(std::fmod(p.from_rad, 2.0 * M_PI) + 2.0 * M_PI, 2.0 * M_PI);
    arcs.emplace_back(from, from + (p.to_rad - p.from_rad));
    arcs.emplace_back(from + 2.0 * M_PI, from + 2.0 * M_PI + (p.to_rad - p.from_rad));
  }
  std::sort(arcs.begin(), arcs.end());
  if (arcs.empty()) return false;
  const double start = arcs.front().first;
  double reach = start;
  for (const auto& [from, to] : arcs) {
    if (from > reach + slack_rad) break;
    reach = std::max(reach, to);
  }
  return reach >= start + 2.0 * M_PI - slack_rad;
}

std::string name_list(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size() && i < 3; ++i) s += (i ? ", '" : "'") + names[i] + "'";
  if (names.size() > 3) s += ", ...";
  return s;
}

}  // namespace

double horizontal_distance_m(const TriangleMesh& mesh, double x_m, double y_m, double z_lo_m,
                             double z_hi_m) {
  double best = INFINITY;
  const auto& v = mesh.vertices_m;
  for (const auto& t : mesh.triangles) {
    const double lo = std::min({v[t[0]][2], v[t[1]][2], v[t[2]][2]});
    const double hi = std::max({v[t[0]][2], v[t[1]][2], v[t[2]][2]});
    if (hi < z_lo_m || lo > z_hi_m) continue;
    const auto shifted = [&](int k) {
      return std::array<double, 3>{v[k][0] - x_m, v[k][1] - y_m, 0.0};
    };
    best =
        std::min(best, origin_to_projected_triangle(shifted(t[0]), shifted(t[1]), shifted(t[2])));
  }
  return best;
}

double wall_clearance_m(const Arena& arena) {
  double best = INFINITY;
  for (const WallPanel& panel : arena.panels) {
    const auto& v = panel.mesh.vertices_m;
    for (const auto& t : panel.mesh.triangles)
      best = std::min(best, origin_to_projected_triangle(v[t[0]], v[t[1]], v[t[2]]));
  }
  return best;
}

void require_circular_wall(const Arena& arena, const std::string& fidelity_name) {
  const double clearance = wall_clearance_m(arena);
  if (clearance < arena.radius_m - 1e-4) {
    std::ostringstream s;
    s << "fidelity " << fidelity_name << " models the wall as a circle of radius " << arena.radius_m
      << " m, but this arena's wall comes within " << clearance
      << " m of the centre: use the rigid_body dynamics (fidelity dynamic)";
    throw InputError::in_file(arena.source, s.str());
  }
  if (!covers_circle(arena, 1e-6))
    throw InputError::in_file(arena.source, "fidelity " + fidelity_name +
                                                " models the wall as a closed circle, but this "
                                                "arena's wall leaves a gap: use the rigid_body "
                                                "dynamics (fidelity dynamic)");
}

double ObstacleFootprint::distance(double x, double y, double& nx, double& ny) const {
  const double dx = x - cx_m, dy = y - cy_m;
  if (!box) {
    const double d = std::hypot(dx, dy);
    if (d > 0.0) {
      nx = dx / d;
      ny = dy / d;
    } else {
      nx = 1.0;
      ny = 0.0;
    }
    return d - radius_m;
  }
  // In the box's frame: (lx, ly).
  const double lx = dx * ux + dy * uy, ly = -dx * uy + dy * ux;
  const double qx = std::clamp(lx, -half_x_m, half_x_m), qy = std::clamp(ly, -half_y_m, half_y_m);
  double mx, my, d;
  if (qx == lx && qy == ly) {  // inside: leave by the nearest side
    const double to_x = half_x_m - std::abs(lx), to_y = half_y_m - std::abs(ly);
    if (to_x <= to_y) {
      mx = lx >= 0 ? 1.0 : -1.0;
      my = 0.0;
    } else {
      mx = 0.0;
      my = ly >= 0 ? 1.0 : -1.0;
    }
    d = -std::min(to_x, to_y);
  } else {
    d = std::hypot(lx - qx, ly - qy);
    mx = (lx - qx) / d;
    my = (ly - qy) / d;
  }
  nx = mx * ux - my * uy;
  ny = mx * uy + my * ux;
  return d;
}

std::vector<ObstacleFootprint> obstacle_footprints(const Arena& arena, double body_height_m,
                                                   const std::string& fidelity_name) {
  std::vector<ObstacleFootprint> out;
  std::vector<std::string> refused;
  for (const Obstacle& o : arena.obstacles) {
    double z_min = INFINITY, z_max = -INFINITY;
    for (const auto& v : o.mesh.vertices_m) {
      z_min = std::min(z_min, v[2]);
      z_max = std::max(z_max, v[2]);
    }
    if (z_min >= body_height_m || z_max <= 0.0) continue;  // above the body or under the floor
    if (o.shape == ObstacleShape::mesh || !o.upright()) {
      refused.push_back(o.name);
      continue;
    }
    ObstacleFootprint f;
    f.name = o.name;
    f.box = o.shape == ObstacleShape::box;
    f.cx_m = o.position_m[0];
    f.cy_m = o.position_m[1];
    f.z_min_m = z_min;
    f.z_max_m = z_max;
    if (f.box) {
      const double n = std::hypot(o.rotation[0][0], o.rotation[1][0]);
      f.ux = o.rotation[0][0] / n;
      f.uy = o.rotation[1][0] / n;
      f.half_x_m = o.box_size_m[0] / 2.0;
      f.half_y_m = o.box_size_m[1] / 2.0;
    } else {
      f.radius_m = o.cylinder_radius_m;
    }
    out.push_back(f);
  }
  if (!refused.empty())
    throw InputError::in_file(arena.source, "fidelity " + fidelity_name +
                                                " (kinematic dynamics) cannot represent obstacle " +
                                                name_list(refused) +
                                                " (a mesh or a tilted shape): use the rigid_body "
                                                "dynamics (fidelity dynamic)");
  return out;
}

bool push_out_of_obstacles(const std::vector<ObstacleFootprint>& footprints, double radius_m,
                           Pose2& pose) {
  bool moved = false;
  for (const ObstacleFootprint& f : footprints) {
    double nx, ny;
    const double d = f.distance(pose.x_m, pose.y_m, nx, ny);
    if (d >= radius_m) continue;
    pose.x_m += (radius_m - d) * nx;
    pose.y_m += (radius_m - d) * ny;
    moved = true;
  }
  return moved;
}

}  // namespace foresight
