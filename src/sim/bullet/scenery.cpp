#include "sim/bullet/scenery.hpp"

#include <BulletCollision/NarrowPhaseCollision/btRaycastCallback.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "foresight/core/error.hpp"
#include "rollout/arena_geometry.hpp"
#include "sim/bullet/scenery_impl.hpp"

namespace foresight {
namespace {

/// Keeps the nearest triangle hit; returning the fraction makes Bullet skip farther triangles.
/// The nearest hit of one ray over every object it is tried against: returning the fraction
/// makes Bullet skip farther triangles, in this object and the ones tried after it.
class NearestTriangleHit final : public btTriangleRaycastCallback {
 public:
  NearestTriangleHit(const btVector3& from, const btVector3& to)
      : btTriangleRaycastCallback(from, to, kF_None) {}
  btScalar reportHit(const btVector3& normal, btScalar fraction, int, int) override {
    normal_ = normal;
    hit_object_ = current_;
    return fraction;
  }
  void set_current(const SceneryObject* o) { current_ = o; }
  const SceneryObject* hit_object() const { return hit_object_; }
  const btVector3& normal() const { return normal_; }

 private:
  btVector3 normal_{0, 0, 0};
  const SceneryObject* current_ = nullptr;
  const SceneryObject* hit_object_ = nullptr;
};

/// Appends the triangles Bullet reports, in its order, as RayTriangles.
class CollectRayTriangles final : public btTriangleCallback {
 public:
  explicit CollectRayTriangles(std::vector<RayTriangle>& out) : out_(out) {}
  void processTriangle(btVector3* triangle, int, int) override {
    RayTriangle t;
    t.z_min_m = INFINITY;
    t.z_max_m = -INFINITY;
    const btVector3 centroid = (triangle[0] + triangle[1] + triangle[2]) / 3;
    for (int k = 0; k < 3; ++k) {
      t.vertex[k] = triangle[k];
      const btVector3 corner = centroid + (triangle[k] - centroid) * (1.0 + 3e-3);
      t.footprint_x_m[k] = corner.x();
      t.footprint_y_m[k] = corner.y();
      t.z_min_m = std::min(t.z_min_m, corner.z());
      t.z_max_m = std::max(t.z_max_m, corner.z());
    }
    out_.push_back(t);
  }

 private:
  std::vector<RayTriangle>& out_;
};

/// A segment from `from` to `to` with its inverse direction, for box tests.
struct Segment {
  Vec3 from, to, inverse;
  Segment(const Vec3& a, const Vec3& b) : from(a), to(b) {
    for (int k = 0; k < 3; ++k) inverse[k] = 1.0 / (b[k] - a[k]);  // +-inf along an axis it keeps
  }
  /// Whether the part of the segment up to fraction `limit` meets the box [lo, hi] (slab test).
  bool meets(const btVector3& lo, const btVector3& hi, double limit) const {
    double t0 = 0.0, t1 = limit;
    for (int k = 0; k < 3; ++k) {
      if (std::isinf(inverse[k])) {
        if (from[k] < lo[k] || from[k] > hi[k]) return false;
        continue;
      }
      double u = (lo[k] - from[k]) * inverse[k], v = (hi[k] - from[k]) * inverse[k];
      if (u > v) std::swap(u, v);
      t0 = std::max(t0, u);
      t1 = std::min(t1, v);
      if (t0 > t1) return false;
    }
    return true;
  }
};

/// The bin (0 .. kWallBins - 1) of pseudo-azimuth `p` in [0, 4).
int wall_bin(double p) {
  return std::clamp(static_cast<int>(p / 4.0 * kWallBins), 0, kWallBins - 1);
}

double azimuth_of_centroid(const TriangleMesh& m, std::size_t k) {
  const auto& v = m.vertices_m;
  const auto& t = m.triangles[k];
  return pseudo_azimuth(v[t[0]][0] + v[t[1]][0] + v[t[2]][0], v[t[0]][1] + v[t[1]][1] + v[t[2]][1]);
}

/// The triangles of `mesh` that `keep` accepts, cut into chunks by the azimuth of their
/// centroids (kWallBins to the turn); empty chunks are left out.
template <class Keep>
std::vector<TriangleMesh> wall_chunks(const TriangleMesh& mesh, const Keep& keep) {
  std::array<TriangleMesh, kWallBins> chunks;
  for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
    const auto& t = mesh.triangles[k];
    if (!keep(t)) continue;
    TriangleMesh& chunk = chunks[wall_bin(azimuth_of_centroid(mesh, k))];
    const int base = static_cast<int>(chunk.vertices_m.size());
    for (int j = 0; j < 3; ++j) chunk.vertices_m.push_back(mesh.vertices_m[t[j]]);
    chunk.triangles.push_back({base, base + 1, base + 2});
  }
  std::vector<TriangleMesh> out;
  for (auto& c : chunks)
    if (!c.triangles.empty()) out.push_back(std::move(c));
  return out;
}

/// Whether `mesh` is the closed surface of a solid wound outwards: every edge is shared by
/// exactly two triangles that run along it in opposite directions, and the enclosed volume is
/// positive.
bool is_closed_outward(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> edges;  // directed edge -> count
  double volume6 = 0.0;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
    const auto &a = mesh.vertices_m[t[0]], &b = mesh.vertices_m[t[1]], &c = mesh.vertices_m[t[2]];
    volume6 += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
               a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  for (const auto& [edge, count] : edges) {
    const auto reverse = edges.find({edge.second, edge.first});
    if (count != 1 || reverse == edges.end() || reverse->second != 1) return false;
  }
  return volume6 > 0.0;
}

/// Whether triangle `t` of a closed, outward-wound wall can face a ray origin o somewhere in
/// `origins` (|o_xy| <= clearance, z between its bounds): max over them of (o - q) . n > 0 for
/// its outward normal n and any of its points q. A ray from outside a closed solid first meets
/// it where it enters, on a face that faces the ray's origin, so a triangle that faces no
/// possible origin is never the first hit.
bool can_face(const TriangleMesh& mesh, const std::array<int, 3>& t, double clearance_m,
              const RayOrigins& origins) {
  const auto &a = mesh.vertices_m[t[0]], &b = mesh.vertices_m[t[1]], &c = mesh.vertices_m[t[2]];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]},
               w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(len > 0.0)) return false;  // a degenerate triangle has no area to hit
  for (double& x : n) x /= len;
  const double plane = n[0] * a[0] + n[1] * a[1] + n[2] * a[2];
  const double height = n[2] > 0.0   ? origins.z_max_m * n[2]
                        : n[2] < 0.0 ? origins.z_min_m * n[2]
                                     : 0.0;
  const double best = clearance_m * std::hypot(n[0], n[1]) + height;
  return best - plane > -1e-9;
}

SceneryObject make_object(const std::string& name, bool wall, const TriangleMesh& mesh,
                          double reflectance) {
  SceneryObject o;
  o.name = name;
  o.wall = wall;
  o.reflectance = reflectance;
  o.triangles = std::make_unique<btTriangleMesh>(true, true);
  const auto& v = mesh.vertices_m;
  for (const auto& t : mesh.triangles)
    o.triangles->addTriangle(btVector3(v[t[0]][0], v[t[0]][1], v[t[0]][2]),
                             btVector3(v[t[1]][0], v[t[1]][1], v[t[1]][2]),
                             btVector3(v[t[2]][0], v[t[2]][1], v[t[2]][2]));
  o.surface = std::make_unique<btBvhTriangleMeshShape>(o.triangles.get(), true, true);
  o.surface->setMargin(0.0);  // contacts: the moving shape's margin suffices; rays ignore it
  o.aabb_min = btVector3(INFINITY, INFINITY, INFINITY);
  o.aabb_max = -o.aabb_min;
  for (const auto& p : v) {
    o.aabb_min.setMin(btVector3(p[0], p[1], p[2]));
    o.aabb_max.setMax(btVector3(p[0], p[1], p[2]));
  }
  o.centre_x_m = (o.aabb_min.x() + o.aabb_max.x()) / 2;
  o.centre_y_m = (o.aabb_min.y() + o.aabb_max.y()) / 2;
  for (const auto& p : v)
    o.bound_radius_m =
        std::max(o.bound_radius_m, std::hypot(p[0] - o.centre_x_m, p[1] - o.centre_y_m));
  return o;
}

void add_primitive(SceneryObject& o, const Obstacle& obstacle) {
  btMatrix3x3 basis;
  for (int r = 0; r < 3; ++r)
    basis[r] = btVector3(obstacle.rotation[r][0], obstacle.rotation[r][1], obstacle.rotation[r][2]);
  o.primitive_pose = btTransform(
      basis, btVector3(obstacle.position_m[0], obstacle.position_m[1], obstacle.position_m[2]));
  if (obstacle.shape == ObstacleShape::box) {
    o.primitive = std::make_unique<btBoxShape>(btVector3(
        obstacle.box_size_m[0] / 2, obstacle.box_size_m[1] / 2, obstacle.box_size_m[2] / 2));
  } else if (obstacle.shape == ObstacleShape::cylinder) {
    o.primitive = std::make_unique<btCylinderShapeZ>(btVector3(
        obstacle.cylinder_radius_m, obstacle.cylinder_radius_m, obstacle.cylinder_length_m / 2));
  } else {
    return;
  }
  // The margin stays inside the shape's outer surface; it must not exceed half its thinnest side.
  const double thinnest =
      obstacle.shape == ObstacleShape::box
          ? *std::min_element(obstacle.box_size_m.begin(), obstacle.box_size_m.end())
          : std::min(2 * obstacle.cylinder_radius_m, obstacle.cylinder_length_m);
  o.primitive->setMargin(std::min(kPrimitiveMarginM, thinnest / 4));
}

}  // namespace

Scenery::Scenery(const Arena& arena, const IrRayModel* ray_model,
                 const std::string& calibration_source, const RayOrigins& origins)
    : impl_(std::make_unique<Impl>()) {
  const auto reflectance = [&](const std::string& surface, const std::string& what) {
    return surface_reflectance(ray_model, surface, what, arena.source, calibration_source);
  };
  impl_->wall_clearance_m = foresight::wall_clearance_m(arena);
  for (const WallPanel& p : arena.panels) {
    const double rho = reflectance(p.surface, "wall '" + p.surface + "'");
    const std::string name = "wall '" + p.surface + "'";
    impl_->walls.push_back(make_object(name, true, p.mesh, rho));
    // Rays: only the triangles a ray from where sensors can be may meet first.
    const bool closed = origins.cull && is_closed_outward(p.mesh);
    const auto seen = [&](const std::array<int, 3>& t) {
      return !closed || can_face(p.mesh, t, impl_->wall_clearance_m, origins);
    };
    for (const TriangleMesh& chunk : wall_chunks(p.mesh, seen)) {
      const int b = wall_bin(azimuth_of_centroid(chunk, 0));
      const double centre = (b + 0.5) * (4.0 / kWallBins);
      for (const auto& v : chunk.vertices_m)
        impl_->bin_overhang =
            std::max(impl_->bin_overhang,
                     std::abs(wrap_pseudo(pseudo_azimuth(v[0], v[1]) - centre)) - 2.0 / kWallBins);
      impl_->wall_bins[b].push_back(static_cast<int>(impl_->ray_walls.size()));
      SceneryObject o = make_object(name, true, chunk, rho);
      // Every triangle, in the order Bullet's BVH walks them (the order a ray test of the chunk
      // tries them in).
      o.first_triangle = static_cast<int>(impl_->ray_triangles.size());
      CollectRayTriangles collect(impl_->ray_triangles);
      const btVector3 pad(1.0, 1.0, 1.0);
      o.surface->processAllTriangles(&collect, o.aabb_min - pad, o.aabb_max + pad);
      o.triangle_count = static_cast<int>(impl_->ray_triangles.size()) - o.first_triangle;
      // Rays read the collected triangles: the chunk's own BVH and mesh have served.
      o.surface.reset();
      o.triangles.reset();
      impl_->ray_walls.push_back(std::move(o));
    }
  }
  for (const Obstacle& o : arena.obstacles) {
    impl_->obstacles.push_back(make_object("obstacle '" + o.name + "'", false, o.mesh,
                                           reflectance(o.surface, "obstacle '" + o.name + "'")));
    add_primitive(impl_->obstacles.back(), o);
  }
}

Scenery::~Scenery() = default;

double Scenery::wall_clearance_m() const { return impl_->wall_clearance_m; }

void Scenery::cast_fan(const Vec3& from_m, const Vec3* directions, int count, double length_m,
                       RayHit* hits) const {
  const double clearance2 = impl_->wall_clearance_m * impl_->wall_clearance_m;
  // The disc within the wall clearance is convex: rays whose ends all lie inside it miss every
  // wall. Obstacles: their horizontal bounding circles.
  bool possible = from_m[0] * from_m[0] + from_m[1] * from_m[1] >= clearance2;
  for (int j = 0; j < count && !possible; ++j) {
    const double x = from_m[0] + length_m * directions[j][0],
                 y = from_m[1] + length_m * directions[j][1];
    possible = x * x + y * y >= clearance2;
  }
  for (std::size_t k = 0; k < impl_->obstacles.size() && !possible; ++k) {
    const SceneryObject& o = impl_->obstacles[k];
    const double dx = from_m[0] - o.centre_x_m, dy = from_m[1] - o.centre_y_m,
                 r = length_m + o.bound_radius_m;
    possible = dx * dx + dy * dy <= r * r;
  }
  for (int j = 0; j < count; ++j)
    hits[j] = possible ? cast(from_m, directions[j], length_m) : RayHit{};
}

RayHit Scenery::cast(const Vec3& from_m, const Vec3& direction, double length_m,
                     bool walls_only) const {
  const Vec3 to_m{from_m[0] + length_m * direction[0], from_m[1] + length_m * direction[1],
                  from_m[2] + length_m * direction[2]};
  const btVector3 from(from_m[0], from_m[1], from_m[2]), to(to_m[0], to_m[1], to_m[2]);
  const Segment segment(from_m, to_m);
  NearestTriangleHit callback(from, to);
  const auto try_object = [&](const SceneryObject& o) {
    if (!segment.meets(o.aabb_min, o.aabb_max, callback.m_hitFraction)) return;
    callback.set_current(&o);
    o.surface->performRaycast(&callback, from, to);
  };
  // A wall chunk: its triangles in the order its BVH would visit them, each given to Bullet's
  // ray-triangle test unless the ray's horizontal line misses the triangle's footprint (see
  // RayTriangle); the same hits as performRaycast, without walking a tree for every ray.
  const double ex = to_m[0] - from_m[0], ey = to_m[1] - from_m[1];
  const double z_lo = std::min(from_m[2], to_m[2]), z_hi = std::max(from_m[2], to_m[2]);
  const auto try_wall = [&](const SceneryObject& o) {
    if (!segment.meets(o.aabb_min, o.aabb_max, callback.m_hitFraction)) return;
    callback.set_current(&o);
    const RayTriangle* t = impl_->ray_triangles.data() + o.first_triangle;
    for (int k = 0; k < o.triangle_count; ++k, ++t) {
      if (t->z_max_m < z_lo || t->z_min_m > z_hi) continue;
      double lo = INFINITY, hi = -INFINITY;
      for (int j = 0; j < 3; ++j) {
        const double side =
            (t->footprint_x_m[j] - from_m[0]) * ey - (t->footprint_y_m[j] - from_m[1]) * ex;
        lo = std::min(lo, side);
        hi = std::max(hi, side);
      }
      if (lo > 0.0 || hi < 0.0) continue;
      // Bullet's test reads the triangle only.
      callback.btTriangleRaycastCallback::processTriangle(const_cast<btVector3*>(t->vertex), 0, k);
    }
  };
  // The disc within the wall clearance is convex: a segment with both ends inside it misses
  // every wall.
  const double clearance = impl_->wall_clearance_m;
  const double r_from = std::sqrt(from_m[0] * from_m[0] + from_m[1] * from_m[1]);
  const double r_to = std::sqrt(to_m[0] * to_m[0] + to_m[1] * to_m[1]);
  if (r_from >= clearance || r_to >= clearance) {
    // The azimuths a segment crosses lie between its ends' (the short way round) unless it passes
    // near the axis; visit the bins they cover, widened by the chunks' overhang (all in
    // pseudo-azimuth, which orders directions as the azimuth does).
    const double dx = to_m[0] - from_m[0], dy = to_m[1] - from_m[1];
    const double len2 = dx * dx + dy * dy;
    const double t =
        len2 > 0 ? std::clamp(-(from_m[0] * dx + from_m[1] * dy) / len2, 0.0, 1.0) : 0.0;
    const double nx = from_m[0] + t * dx, ny = from_m[1] + t * dy;
    const bool near_axis = nx * nx + ny * ny < 1e-6;
    int first = 0, count = kWallBins;
    if (!near_axis) {
      const double a = pseudo_azimuth(from_m[0], from_m[1]);
      const double sweep = wrap_pseudo(pseudo_azimuth(to_m[0], to_m[1]) - a);
      const double lo = a + std::min(0.0, sweep) - impl_->bin_overhang;
      const double hi = a + std::max(0.0, sweep) + impl_->bin_overhang;
      const double width = 4.0 / kWallBins;
      const long lo_bin = static_cast<long>(std::floor(lo / width));
      const long hi_bin = static_cast<long>(std::floor(hi / width));
      count = static_cast<int>(std::min<long>(kWallBins, hi_bin - lo_bin + 1));
      first = static_cast<int>(((lo_bin % kWallBins) + kWallBins) % kWallBins);
    }
    for (int k = 0; k < count; ++k)
      for (int index : impl_->wall_bins[(first + k) % kWallBins]) try_wall(impl_->ray_walls[index]);
  }
  if (!walls_only)
    for (const SceneryObject& o : impl_->obstacles) try_object(o);
  RayHit hit;
  const SceneryObject* hit_object = callback.hit_object();
  if (hit_object == nullptr) return hit;
  const btVector3& normal = callback.normal();
  hit.hit = true;
  hit.distance_m = callback.m_hitFraction * length_m;
  hit.cos_incidence = std::min(1.0, std::abs(normal.x() * direction[0] + normal.y() * direction[1] +
                                             normal.z() * direction[2]));
  hit.reflectance = hit_object->reflectance;
  return hit;
}

}  // namespace foresight
