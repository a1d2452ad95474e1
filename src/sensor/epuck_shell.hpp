#pragma once
// Another e-puck's shell as the IR sensors see it: the surface that the shell sweep calibrates
// (`calibrate ir`, ir_ray.reflectance.epuck_shell) and that the simulators of swarms give every
// other robot, a vertical cylinder about the robot's centre (ray_circle.hpp). Internal to the
// library.

namespace foresight {

/// The surface name of another e-puck's shell: the sweep's cells against it, and the
/// reflectance the simulators read for it.
inline constexpr const char* kEpuckShellSurface = "epuck_shell";

/// Radius (m) of the shell: a vertical cylinder of 35.5 mm, the set-up of the shell sweep that
/// ../shared/data/recorded/README.md describes (a fact of the measurement, not a fitted value).
/// Every fidelity's sensors see another robot as this cylinder (rollout/robot_shells.hpp);
/// contacts keep the robot model's body radius (body_radius_m, 35.0 mm).
inline constexpr double kEpuckShellRadiusM = 0.0355;

}  // namespace foresight
