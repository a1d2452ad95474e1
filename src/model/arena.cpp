// The arena from its URDF, and its surfaces (see foresight/model/arena.hpp).
#include "foresight/model/arena.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "foresight/core/error.hpp"
#include "model/urdf_document.hpp"

namespace foresight {
namespace {

using urdf_document::placed_mesh;
using urdf_document::pose_in_root;
using urdf_document::to_eigen;

bool has_mesh(const urdf::LinkConstSharedPtr& link) {
  for (const auto& c : link->collision_array)
    if (c && c->geometry && c->geometry->type == urdf::Geometry::MESH) return true;
  return false;
}

/// The arc [from, to] (to > from, from in (-pi, pi]) that a set of azimuths covers: the
/// complement of the largest gap between neighbouring azimuths around the circle.
std::pair<double, double> azimuth_span(std::vector<double> a) {
  std::sort(a.begin(), a.end());
  double gap = a.front() + 2.0 * M_PI - a.back();  // the gap that wraps past +-pi
  std::size_t after = 0;                           // index of the azimuth that ends the gap
  for (std::size_t k = 1; k < a.size(); ++k) {
    if (a[k] - a[k - 1] > gap) {
      gap = a[k] - a[k - 1];
      after = k;
    }
  }
  const double from = a[after];
  return {from, from + 2.0 * M_PI - gap};
}

/// The surface material of a wall or obstacle link: the name of its visual material.
std::string surface_of(const std::string& path, const urdf::LinkConstSharedPtr& link,
                       const char* what) {
  if (!link->visual || link->visual->material_name.empty())
    throw InputError::in_file(
        path, std::string(what) + " link '" + link->name + "' names no surface material");
  return link->visual->material_name;
}

bool is_obstacle(const urdf::LinkConstSharedPtr& link) {
  for (const auto& c : link->collision_array) {
    if (!c || !c->geometry) continue;
    if (c->geometry->type != urdf::Geometry::MESH) return true;
    if (link->name.rfind("obstacle", 0) == 0) return true;
  }
  return false;
}

/// Collision element `k` of an obstacle link, with its frame and its surface in the arena frame.
Obstacle read_obstacle(const std::string& path, const urdf::LinkConstSharedPtr& link,
                       std::size_t k) {
  const urdf::CollisionSharedPtr& c = link->collision_array[k];
  Obstacle o;
  o.name =
      link->collision_array.size() == 1 ? link->name : link->name + "[" + std::to_string(k) + "]";
  o.surface = surface_of(path, link, "obstacle");
  if (!c || !c->geometry)
    throw InputError::in_file(path, "obstacle '" + o.name + "' has no geometry");
  const Eigen::Isometry3d t = pose_in_root(link) * to_eigen(c->origin);
  const auto positive = [&](double v, const char* what) {
    if (!(v > 0.0 && v <= 100.0)) {
      std::ostringstream s;
      s << "obstacle '" << o.name << "': " << what << " " << v << " m must be in (0, 100]";
      throw InputError::in_file(path, s.str());
    }
  };
  switch (c->geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(*c->geometry);
      o.shape = ObstacleShape::box;
      o.box_size_m = {box.dim.x, box.dim.y, box.dim.z};
      for (double d : o.box_size_m) positive(d, "box size");
      o.mesh = box_surface(o.box_size_m);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(*c->geometry);
      o.shape = ObstacleShape::cylinder;
      o.cylinder_radius_m = cylinder.radius;
      o.cylinder_length_m = cylinder.length;
      positive(o.cylinder_radius_m, "cylinder radius");
      positive(o.cylinder_length_m, "cylinder length");
      o.mesh = cylinder_surface(o.cylinder_radius_m, o.cylinder_length_m, 1e-5);
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(*c->geometry);
      if (mesh.filename.empty())
        throw InputError::in_file(path, "obstacle '" + o.name + "' names an empty mesh file");
      o.shape = ObstacleShape::mesh;
      // Placed by `t` below, with the other shapes.
      o.mesh = placed_mesh(path, "obstacle '" + o.name + "'", mesh.filename, mesh.scale,
                           Eigen::Isometry3d::Identity());
      break;
    }
    default:
      throw InputError::in_file(
          path, "obstacle '" + o.name + "': only box, cylinder and mesh obstacles are supported");
  }
  for (int r = 0; r < 3; ++r) {
    o.position_m[r] = t.translation()[r];
    for (int col = 0; col < 3; ++col) o.rotation[r][col] = t.linear()(r, col);
  }
  for (auto& v : o.mesh.vertices_m) {
    const Eigen::Vector3d p = t * Eigen::Vector3d(v[0], v[1], v[2]);
    v = {p.x(), p.y(), p.z()};
  }
  return o;
}

}  // namespace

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

Arena load_arena(const std::string& urdf_path) {
  const urdf::ModelInterfaceSharedPtr model = urdf_document::parse_urdf_file(urdf_path);
  Arena arena;
  arena.source = urdf_path;
  arena.radius_m = INFINITY;
  // Each mesh is bounded on its own (load_mesh); the arena's meshes together as well, since a
  // URDF may name a large mesh many times.
  std::size_t triangles = 0;
  const auto count = [&](const TriangleMesh& m) {
    triangles += m.triangles.size();
    if (triangles > kMaxMeshTriangles) {
      throw InputError::in_file(urdf_path, "the arena's meshes hold more than " +
                                               std::to_string(kMaxMeshTriangles) +
                                               " triangles in all");
    }
  };
  for (const auto& [name, link] : model->links_) {
    if (is_obstacle(link)) {
      for (std::size_t k = 0; k < link->collision_array.size(); ++k) {
        arena.obstacles.push_back(read_obstacle(urdf_path, link, k));
        count(arena.obstacles.back().mesh);
      }
      continue;
    }
    if (!has_mesh(link)) continue;
    WallPanel panel;
    panel.surface = surface_of(urdf_path, link, "wall");
    panel.mesh = urdf_document::link_mesh(urdf_path, link);
    count(panel.mesh);
    std::vector<double> azimuths;
    for (const auto& v : panel.mesh.vertices_m) {
      arena.radius_m = std::min(arena.radius_m, std::hypot(v[0], v[1]));
      arena.wall_height_m = std::max(arena.wall_height_m, v[2]);
      azimuths.push_back(std::atan2(v[1], v[0]));
    }
    const auto [lo, hi] = azimuth_span(azimuths);
    panel.from_rad = lo;
    panel.to_rad = hi;
    arena.panels.push_back(std::move(panel));
  }
  if (arena.panels.empty())
    throw InputError::in_file(urdf_path, "arena has no wall (no mesh link)");
  urdf_document::require_in_range(urdf_path, "arena inner radius", arena.radius_m, 0.05, 100.0);
  return arena;
}

}  // namespace foresight
