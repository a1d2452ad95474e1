// The robot model from its URDF (see foresight/model/robot_model.hpp).
#include "foresight/model/robot_model.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "foresight/core/error.hpp"
#include "model/urdf_document.hpp"

namespace foresight {
namespace {

using urdf_document::pose_in_root;
using urdf_document::to_eigen;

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

/// The mass properties of `link` and every link fixed to it (through fixed joints), merged:
/// each link with its fixed children's groups in their order. Without recursion, so that a
/// long chain of links cannot overflow the stack.
RigidInertia rigid_group_inertia(const urdf::LinkConstSharedPtr& link) {
  const auto fixed_children = [](const urdf::LinkConstSharedPtr& l) {
    std::vector<urdf::LinkConstSharedPtr> out;
    for (const auto& child : l->child_links)
      if (child->parent_joint && child->parent_joint->type == urdf::Joint::FIXED)
        out.push_back(child);
    return out;
  };
  std::vector<urdf::LinkConstSharedPtr> order{link};  // breadth first: parents before children
  for (std::size_t i = 0; i < order.size(); ++i)
    for (const urdf::LinkConstSharedPtr& child : fixed_children(order[i])) order.push_back(child);
  std::map<const urdf::Link*, RigidInertia> group;
  for (auto it = order.rbegin(); it != order.rend(); ++it) {  // children before parents
    RigidInertia total = link_inertia(*it);
    for (const urdf::LinkConstSharedPtr& child : fixed_children(*it))
      total = merge(total, group.at(child.get()));
    group[it->get()] = total;
  }
  return group.at(link.get());
}

}  // namespace

RobotModel load_robot(const std::string& urdf_path) {
  const urdf::ModelInterfaceSharedPtr model = urdf_document::parse_urdf_file(urdf_path);
  RobotModel robot;
  robot.source = urdf_path;
  const urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) throw InputError::in_file(urdf_path, "URDF has no root link");
  robot.body_mesh = urdf_document::link_mesh(urdf_path, root);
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
    urdf_document::require_in_range(urdf_path, name + " distance from the robot centre",
                                    std::hypot(robot.ir[i].x_m, robot.ir[i].y_m), 0.0, 1.0);
  }
  for (const auto& [name, link] : model->links_)
    if (link->inertial) robot.mass_kg += link->inertial->mass;

  urdf_document::require_in_range(urdf_path, "wheel radius", robot.wheel_radius_m, 1e-3, 1.0);
  urdf_document::require_in_range(urdf_path, "wheel separation", robot.wheel_separation_m, 1e-3,
                                  2.0);
  urdf_document::require_in_range(urdf_path, "body radius", robot.body_radius_m, 1e-3, 2.0);
  return robot;
}

}  // namespace foresight
