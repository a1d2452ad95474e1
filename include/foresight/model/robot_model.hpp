#pragma once
/// \file The robot's geometry as every simulator sees it, read from a URDF.
#include <array>
#include <string>

#include "foresight/core/robot_io.hpp"
#include "foresight/export.hpp"
#include "foresight/model/mesh.hpp"

namespace foresight {

/// Where one IR sensor sits on the robot: position and heading of its axis in the robot frame
/// B (x forward, y left, z up, origin at the middle of the wheel axle on the floor).
struct IrMount {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  double heading_rad = 0.0;  ///< direction of the sensor axis, counter-clockwise from +x
};

/// Mass properties of one rigid part of the robot, from its URDF `<inertial>`; all zero when
/// the link has none.
struct RigidInertia {
  double mass_kg = 0.0;
  std::array<double, 3> com_m{};  ///< centre of mass in the robot frame B
  /// Inertia tensor about the centre of mass, in the axes of B (kg m^2, symmetric).
  std::array<std::array<double, 3>, 3> inertia_kg_m2{};
};

/// Immutable description of a differential-drive robot. Loaded once; shared by all rollouts.
struct RobotModel {
  std::string source;  ///< the URDF it came from
  double wheel_radius_m = 0.0;
  double wheel_separation_m = 0.0;  ///< distance between the two wheel contact points
  double body_radius_m = 0.0;       ///< radius of the body's footprint about the robot origin
  double body_height_m = 0.0;
  double mass_kg = 0.0;  ///< total mass of all links
  std::array<IrMount, kIrSensorCount> ir{};
  TriangleMesh body_mesh;            ///< the base link's collision mesh in the robot frame
  double wheel_width_m = 0.0;        ///< length of the wheels' collision cylinders
  double wheel_axle_height_m = 0.0;  ///< height of the wheel axle above the floor (B's z)
  /// The body: the root link with every link fixed to it (sensors), merged.
  RigidInertia body_inertia;
  std::array<RigidInertia, 2> wheel_inertia{};  ///< left, right wheel
};

/// Reads a robot from a URDF file through urdfdom: the base link's collision mesh (through
/// assimp; its footprint gives the body radius), the two wheels (links on continuous joints
/// whose collision is a cylinder along the joint axis; the one with the larger y is the left
/// wheel), the fixed links `ir0`..`ir7`, and the links' inertials. Relative mesh paths resolve
/// against the URDF's directory.
/// Throws InputError (`file: what`) for a missing or malformed URDF, a missing or empty mesh,
/// missing wheels or sensors, or implausible dimensions, and (`file:line: what`) for a URDF
/// beyond its bounds: larger than 16 MiB, nested deeper than 64 levels, more than 2000 links or
/// joints (src/model/urdf_limits.hpp); and for a mesh beyond those of load_mesh.
FORESIGHT_API RobotModel load_robot(const std::string& urdf_path);

}  // namespace foresight
