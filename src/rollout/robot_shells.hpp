#pragma once
// What the IR rays of a robot of a swarm see of the other robots' shells, in every fidelity (the
// kinematic simulator's ray model and the rigid-body simulator's sensors, through IrSensors; the
// kinematic lookup model's lanes follow the same geometry and shell_lookup_reading below).
//
// A shell is a vertical cylinder of radius kEpuckShellRadiusM (sensor/epuck_shell.hpp: 35.5 mm,
// the geometry the shell's reflectance was calibrated on, not the body radius that contacts use)
// about the robot's centre, from the floor up to the body's height. A ray o + t d (d a unit
// vector, maybe tilted: rigid-body motion) meets the cylinder where its horizontal projection
// meets the circle (sensor/ray_circle.hpp): with d_h = |(d_x, d_y)| > 0 and the circle met at
// horizontal distance s along the unit horizontal direction d / d_h,
//     t = s / d_h,   cos(incidence) = d_h cos(alpha_h)
// (the shell's normal is horizontal; alpha_h the incidence angle in the floor plane), and the hit
// counts when o_z + t d_z lies on the shell (0 .. height) and t is within the ray's length. A
// horizontal ray (planar motion) takes d_h = 1 exactly. The nearest of the scenery's hit and the
// shells' wins (the scenery's on a tie; among shells, the first in order).
#include <cstdint>

#include "foresight/model/calibration.hpp"
#include "foresight/model/fidelity.hpp"
#include "rollout/ray_caster.hpp"

namespace foresight {

/// The shells a robot's rays may see: centres (x_m[c], y_m[c]) in the world's floor plane (the
/// reader's own shell is not among them), their top `height_m` above the floor, and their
/// `reflectance`: for the ray sensor model relative to the white wall (ir_ray), for the lookup
/// model the ratio rho of shell_lookup_reading (shell_reflectance gives either).
struct ShellCircles {
  const double* x_m = nullptr;
  const double* y_m = nullptr;
  int count = 0;
  double height_m = 0.0;
  double reflectance = 1.0;
};

/// Replaces each of the `count` hits of the rays from `from_m` along unit `directions` (up to
/// `length_m`) by a nearer one on a shell, as the header says; `horizontal`: every direction is
/// horizontal (d_z = 0, planar motion). Returns the rays whose hit is now a shell's (bit j: ray
/// j; count <= 64). The hot path: no allocation.
std::uint64_t see_shells(const ShellCircles& shells, const Vec3& from_m, const Vec3* directions,
                         int count, double length_m, bool horizontal, RayHit* hits);

/// The shells' `reflectance` of ShellCircles for sensor model `sensor`: the ray model's
/// ir_ray.reflectance of surface epuck_shell; the lookup model's rho = that reflectance over
/// the one of the lookup table's surface (ir_lookup.surface). Throws InputError (naming the
/// calibration's file) when the calibration lacks either (a swarm's need).
double shell_reflectance(const Calibration& calibration, SensorModel sensor);

/// The lookup model's reading of a shell (a surface of relative reflectance rho = ShellCircles'
/// `reflectance` for it): the table was measured face-on on its own surface and knows nothing
/// of reflectance, so the reflected part of its mean and of its noise half-width at the hit
/// distance (`mean`, `half_width`, counts, changed) above their values with nothing in range
/// (`far`, `far_noise`) is scaled by rho:
///     mean = far + rho (mean - far),   half_width = far_noise + rho (half_width - far_noise).
/// A template, so that the kinematic simulator's lanes and IrSensors share it.
template <class T>
void shell_lookup_reading(const T& rho, const T& far, const T& far_noise, T& mean, T& half_width) {
  mean = far + rho * (mean - far);
  half_width = far_noise + rho * (half_width - far_noise);
}

}  // namespace foresight
