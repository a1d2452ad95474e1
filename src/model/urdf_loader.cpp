// URDF reading: the only file that sees urdfdom. Builds RobotModel and Arena values.
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "foresight/arena.hpp"
#include "foresight/error.hpp"
#include "foresight/pose.hpp"
#include "foresight/robot_model.hpp"

namespace foresight {
namespace {

/// Captures urdfdom's console_bridge errors so that they become one InputError line.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty())
      first_error = text;
  }
  std::string first_error;
};

/// Whether following parents from some link of `model` never reaches a root: its joints loop.
/// urdfdom does not check (ros/urdfdom#154): a joint whose child is its own parent or an
/// ancestor still gives a model when some other link is left without a parent.
bool joints_loop(const urdf::ModelInterface& model) {
  for (const auto& [name, link] : model.links_) {
    urdf::LinkConstSharedPtr l = link;
    for (std::size_t up = 0; l && up <= model.links_.size(); ++up) l = l->getParent();
    if (l) return true;
  }
  return false;
}

/// Drops a model whose links may hold each other in a loop of shared pointers (children hold
/// their children; a loop would never be freed).
void release(urdf::ModelInterfaceSharedPtr& model) {
  if (model)
    for (auto& [name, link] : model->links_) {
      link->child_links.clear();
      link->child_joints.clear();
    }
  model.reset();
}

urdf::ModelInterfaceSharedPtr parse_urdf_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError::in_file(path, "file not found");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw InputError::in_file(path, "cannot read file");
  // urdfdom passes some text from the file to console_bridge as a printf format string, so a
  // '%' in an attribute would be interpreted (a "%n" crashes). It also logs an error and drops
  // the element for some malformed elements (a visual with a bad origin) yet returns a model.
  // So the file is first parsed with every '%' replaced, only to capture urdfdom's first error,
  // and then, without an output handler (console_bridge then formats nothing), for the model.
  std::string safe = text.str();
  std::replace(safe.begin(), safe.end(), '%', '?');
  CapturingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr check = urdf::parseURDF(safe);
  console_bridge::restorePreviousOutputHandler();
  const bool parsed = check != nullptr, loops = parsed && joints_loop(*check);
  release(check);
  if (loops) throw InputError::in_file(path, "malformed URDF: its joints form a loop");
  if (!parsed || !handler.first_error.empty()) {
    std::string why = handler.first_error.empty() ? "not a valid URDF" : handler.first_error;
    std::replace(why.begin(), why.end(), '\n', ' ');
    throw InputError::in_file(path, "malformed URDF: " + why);
  }
  console_bridge::noOutputHandler();
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text.str());
  console_bridge::restorePreviousOutputHandler();
  // No loop check again: the first parse refused duplicate link names, so replacing '%' kept
  // the names apart and both parses have the same joint graph.
  if (!model) throw InputError::in_file(path, "malformed URDF: not a valid URDF");
  return model;
}

Eigen::Isometry3d to_eigen(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(p.position.x, p.position.y, p.position.z));
  t.rotate(Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z));
  return t;
}

/// Pose of `link` in the frame of the root link, composed along its chain of parent joints.
Eigen::Isometry3d pose_in_root(const urdf::LinkConstSharedPtr& link) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (urdf::LinkConstSharedPtr l = link; l && l->parent_joint; l = l->getParent())
    t = to_eigen(l->parent_joint->parent_to_joint_origin_transform) * t;
  return t;
}

std::string resolve_mesh_path(const std::string& urdf_path, const std::string& filename) {
  std::string f = filename;
  const std::string file_scheme = "file://";
  const std::string package_scheme = "package://";
  if (f.rfind(file_scheme, 0) == 0) return f.substr(file_scheme.size());
  const std::filesystem::path dir = std::filesystem::path(urdf_path).parent_path();
  if (f.rfind(package_scheme, 0) == 0) {
    // package://NAME/rest: NAME is taken to be a directory at or above the URDF's directory.
    const std::string rest = f.substr(package_scheme.size());
    const std::string package = rest.substr(0, rest.find('/'));
    const std::string inside =
        rest.find('/') == std::string::npos ? "" : rest.substr(rest.find('/') + 1);
    for (std::filesystem::path p = std::filesystem::absolute(dir); !p.empty();
         p = p.parent_path()) {
      if (p.filename() == package) return (p / inside).string();
      if (p == p.parent_path()) break;
    }
    throw InputError::in_file(urdf_path, "cannot resolve mesh '" + filename + "'");
  }
  const std::filesystem::path p(f);
  return p.is_absolute() ? f : (dir / p).string();
}

/// The collision mesh of `link` (or its visual mesh when it has no collision), in the root frame.
TriangleMesh link_mesh(const std::string& urdf_path, const urdf::LinkConstSharedPtr& link) {
  urdf::GeometrySharedPtr geometry;
  urdf::Pose origin;
  if (link->collision && link->collision->geometry) {
    geometry = link->collision->geometry;
    origin = link->collision->origin;
  } else if (link->visual && link->visual->geometry) {
    geometry = link->visual->geometry;
    origin = link->visual->origin;
  }
  if (!geometry || geometry->type != urdf::Geometry::MESH)
    throw InputError::in_file(urdf_path, "link '" + link->name + "' has no mesh geometry");
  const auto& mesh = static_cast<const urdf::Mesh&>(*geometry);
  if (mesh.filename.empty())
    throw InputError::in_file(urdf_path, "link '" + link->name + "' names an empty mesh file");
  TriangleMesh out = load_mesh(resolve_mesh_path(urdf_path, mesh.filename),
                               {mesh.scale.x, mesh.scale.y, mesh.scale.z});
  const Eigen::Isometry3d t = pose_in_root(link) * to_eigen(origin);
  for (auto& v : out.vertices_m) {
    const Eigen::Vector3d p = t * Eigen::Vector3d(v[0], v[1], v[2]);
    v = {p.x(), p.y(), p.z()};
  }
  return out;
}

bool has_mesh(const urdf::LinkConstSharedPtr& link) {
  for (const auto& c : link->collision_array)
    if (c && c->geometry && c->geometry->type == urdf::Geometry::MESH) return true;
  return false;
}

void require_in_range(const std::string& path, const std::string& what, double value_m, double lo_m,
                      double hi_m) {
  if (!(value_m >= lo_m && value_m <= hi_m)) {
    std::ostringstream s;
    s << what << " " << value_m << " m is outside the plausible range [" << lo_m << ", " << hi_m
      << "] m (units must be metres)";
    throw InputError::in_file(path, s.str());
  }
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
      o.mesh = load_mesh(resolve_mesh_path(path, mesh.filename),
                         {mesh.scale.x, mesh.scale.y, mesh.scale.z});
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

struct Wheel {
  double y_m = 0.0;
  double z_m = 0.0;
  double radius_m = 0.0;
  double width_m = 0.0;
  urdf::LinkConstSharedPtr link;
};

std::vector<Wheel> find_wheels(const std::string& path, const urdf::ModelInterface& model) {
  std::vector<Wheel> wheels;
  for (const auto& [name, joint] : model.joints_) {
    if (joint->type != urdf::Joint::CONTINUOUS) continue;
    const urdf::LinkConstSharedPtr child = model.getLink(joint->child_link_name);
    if (!child || !child->collision || !child->collision->geometry ||
        child->collision->geometry->type != urdf::Geometry::CYLINDER)
      throw InputError::in_file(path, "wheel joint '" + name + "' has no cylinder collision");
    const auto& cylinder = static_cast<const urdf::Cylinder&>(*child->collision->geometry);
    const Eigen::Isometry3d link_in_root = pose_in_root(child);
    // A wheel turns about its joint axis, which must be its cylinder's axis and the robot's y.
    const Eigen::Vector3d joint_axis =
        (link_in_root.linear() * Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z))
            .normalized();
    const Eigen::Vector3d cylinder_axis = link_in_root.linear() *
                                          to_eigen(child->collision->origin).linear() *
                                          Eigen::Vector3d::UnitZ();
    if (std::abs(joint_axis.dot(cylinder_axis)) < 0.999 || std::abs(joint_axis.y()) < 0.999)
      throw InputError::in_file(path, "wheel joint '" + name +
                                          "': the joint axis must be the wheel cylinder's axis and "
                                          "the robot's y axis");
    const Eigen::Vector3d at = link_in_root.translation();
    wheels.push_back({at.y(), at.z(), cylinder.radius, cylinder.length, child});
  }
  if (wheels.size() != 2)
    throw InputError::in_file(
        path, "expected 2 wheels on continuous joints, found " + std::to_string(wheels.size()));
  std::sort(wheels.begin(), wheels.end(),
            [](const Wheel& a, const Wheel& b) { return a.y_m > b.y_m; });
  return wheels;
}

/// The inertial of one link in the root frame (zero when it has none).
RigidInertia link_inertia(const urdf::LinkConstSharedPtr& link) {
  RigidInertia out;
  if (!link->inertial) return out;
  const urdf::Inertial& in = *link->inertial;
  const Eigen::Isometry3d t = pose_in_root(link) * to_eigen(in.origin);
  Eigen::Matrix3d local;
  local << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Eigen::Matrix3d inertia = t.linear() * local * t.linear().transpose();
  out.mass_kg = in.mass;
  for (int r = 0; r < 3; ++r) {
    out.com_m[r] = t.translation()[r];
    for (int c = 0; c < 3; ++c) out.inertia_kg_m2[r][c] = inertia(r, c);
  }
  return out;
}

/// Both parts as one rigid body: masses add, the centre of mass is their weighted mean, and
/// each tensor moves to it by the parallel-axis theorem.
RigidInertia merge(const RigidInertia& a, const RigidInertia& b) {
  const double m = a.mass_kg + b.mass_kg;
  if (!(m > 0.0)) return a;
  RigidInertia out;
  out.mass_kg = m;
  for (int r = 0; r < 3; ++r) out.com_m[r] = (a.mass_kg * a.com_m[r] + b.mass_kg * b.com_m[r]) / m;
  for (const RigidInertia* part : {&a, &b}) {
    const Eigen::Vector3d d(part->com_m[0] - out.com_m[0], part->com_m[1] - out.com_m[1],
                            part->com_m[2] - out.com_m[2]);
    const Eigen::Matrix3d shift =
        part->mass_kg * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        out.inertia_kg_m2[r][c] += part->inertia_kg_m2[r][c] + shift(r, c);
  }
  return out;
}

/// The mass properties of `link` and every link fixed to it (through fixed joints), merged.
RigidInertia rigid_group_inertia(const urdf::LinkConstSharedPtr& link) {
  RigidInertia total = link_inertia(link);
  for (const auto& child : link->child_links)
    if (child->parent_joint && child->parent_joint->type == urdf::Joint::FIXED)
      total = merge(total, rigid_group_inertia(child));
  return total;
}

}  // namespace

RobotModel load_robot(const std::string& urdf_path) {
  const urdf::ModelInterfaceSharedPtr model = parse_urdf_file(urdf_path);
  RobotModel robot;
  robot.source = urdf_path;
  const urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) throw InputError::in_file(urdf_path, "URDF has no root link");
  robot.body_mesh = link_mesh(urdf_path, root);
  double z_min = INFINITY, z_max = -INFINITY;
  for (const auto& v : robot.body_mesh.vertices_m) {
    robot.body_radius_m = std::max(robot.body_radius_m, std::hypot(v[0], v[1]));
    z_min = std::min(z_min, v[2]);
    z_max = std::max(z_max, v[2]);
  }
  robot.body_height_m = z_max;
  if (!(z_max > z_min)) throw InputError::in_file(urdf_path, "body mesh is flat");

  const std::vector<Wheel> wheels = find_wheels(urdf_path, *model);
  if (std::abs(wheels[0].radius_m - wheels[1].radius_m) > 1e-9)
    throw InputError::in_file(urdf_path, "the two wheels have different radii");
  robot.wheel_radius_m = wheels[0].radius_m;
  robot.wheel_separation_m = wheels[0].y_m - wheels[1].y_m;
  robot.wheel_width_m = std::min(wheels[0].width_m, wheels[1].width_m);
  robot.wheel_axle_height_m = (wheels[0].z_m + wheels[1].z_m) / 2.0;
  robot.body_inertia = rigid_group_inertia(root);
  robot.wheel_inertia = {rigid_group_inertia(wheels[0].link), rigid_group_inertia(wheels[1].link)};

  for (int i = 0; i < kIrSensorCount; ++i) {
    const std::string name = "ir" + std::to_string(i);
    const urdf::LinkConstSharedPtr link = model->getLink(name);
    if (!link) throw InputError::in_file(urdf_path, "missing IR sensor link '" + name + "'");
    const Eigen::Isometry3d t = pose_in_root(link);
    const Eigen::Vector3d axis = t.linear() * Eigen::Vector3d::UnitX();
    robot.ir[i] = {t.translation().x(), t.translation().y(), t.translation().z(),
                   std::atan2(axis.y(), axis.x())};
    require_in_range(urdf_path, name + " distance from the robot centre",
                     std::hypot(robot.ir[i].x_m, robot.ir[i].y_m), 0.0, 1.0);
  }
  for (const auto& [name, link] : model->links_)
    if (link->inertial) robot.mass_kg += link->inertial->mass;

  require_in_range(urdf_path, "wheel radius", robot.wheel_radius_m, 1e-3, 1.0);
  require_in_range(urdf_path, "wheel separation", robot.wheel_separation_m, 1e-3, 2.0);
  require_in_range(urdf_path, "body radius", robot.body_radius_m, 1e-3, 2.0);
  return robot;
}

Arena load_arena(const std::string& urdf_path) {
  const urdf::ModelInterfaceSharedPtr model = parse_urdf_file(urdf_path);
  Arena arena;
  arena.source = urdf_path;
  arena.radius_m = INFINITY;
  for (const auto& [name, link] : model->links_) {
    if (is_obstacle(link)) {
      for (std::size_t k = 0; k < link->collision_array.size(); ++k)
        arena.obstacles.push_back(read_obstacle(urdf_path, link, k));
      continue;
    }
    if (!has_mesh(link)) continue;
    WallPanel panel;
    panel.surface = surface_of(urdf_path, link, "wall");
    panel.mesh = link_mesh(urdf_path, link);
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
  require_in_range(urdf_path, "arena inner radius", arena.radius_m, 0.05, 100.0);
  return arena;
}

}  // namespace foresight
