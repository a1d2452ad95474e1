#pragma once
/// \file The geometry of an IR sweep (see ir_sweep.hpp): a sensor facing a flat sheet, or
/// another e-puck's shell (surface kEpuckShellSurface, below).
///
/// In the sensor's frame (origin at the sensor, +x along its NOMINAL axis, CCW angles seen from
/// above) the sheet passes through the point (d, 0) and its normal is turned by the sheet angle
/// a from the axis: it is the set of points q with (q - (d, 0)) . (cos a, sin a) = 0. A ray that
/// leaves the sensor at angle theta from the nominal axis (a RayFan angle, mounting error
/// included) meets it after
///     t(theta) = d cos(a) / cos(theta - a)
/// with incidence angle alpha = theta - a, so cos(alpha) = cos(theta - a). The ray misses when
/// cos(theta - a) <= 0 (parallel to the sheet or pointing away from it) or t > max_range.
#include <string>
#include <vector>

#include "foresight/sensor/ir_ray_model.hpp"
#include "sensor/epuck_shell.hpp"  // kEpuckShellSurface, kEpuckShellRadiusM

namespace foresight {

/// Whether cells on `surface` are measured against the shell (the cylinder geometry below).
inline bool is_shell_surface(const std::string& surface) { return surface == kEpuckShellSurface; }

/// The hits of every ray of `fan` on a flat sheet at `distance_m` (>= 0, along the nominal axis)
/// whose normal is turned `sheet_angle_rad` (|a| < pi/2) from the nominal axis, made of a
/// material of `reflectance` (relative to the white arena wall); rays beyond `max_range_m` see
/// nothing. One RayHit per fan ray, in fan order.
std::vector<RayHit> flat_sheet_hits(const RayFan& fan, double distance_m, double sheet_angle_rad,
                                    double reflectance, double max_range_m);

/// The same for sensor parameters `p` whose fan is `fan` (as built by make_ray_fan(p, rays));
/// only the fan's angles enter the geometry.
std::vector<RayHit> flat_sheet_hits(const IrRayParameters& p, const RayFan& fan, double distance_m,
                                    double sheet_angle_rad, double reflectance, double max_range_m);

/// The hits of every ray of `fan` on a vertical cylinder of radius `radius_m` (> 0) placed as a
/// shell sweep's cell at (`distance_m` d >= 0, `bearing_rad` b, |b| < pi/2) is (the recorded
/// sweep's placement, ../shared/data/recorded/README.md, read as its readings show it): the
/// shell stands where the flat sheet of flat_sheet_hits at (d, -b) would stand, touching that
/// sheet's plane at the plane's point nearest the sensor. So its nearest point lies d cos(b) from
/// the sensor and its centre (d cos(b) + r)(cos b, -sin b) in the sensor's frame: the line
/// tangent to the shell at its nearest point crosses the nominal axis at d, and the bearing is
/// positive CLOCKWISE in the sensors' convention (the mounting errors fitted on the sheets,
/// whose angles are counter-clockwise). The README's words (nearest point at d, centre at
/// bearing b counter-clockwise) fit the recorded shell sweep at 9.0x its noise floor, this
/// placement at 1.3x (calibration/README.md). Each ray at fan angle theta meets the cylinder as
/// src/sensor/ray_circle.hpp says, with the centre D cos(theta + b) ahead of it and
/// -D sin(theta + b) to its left (D = d cos(b) + r); rays that miss it or reach it beyond
/// `max_range_m` see nothing. Made of a material of `reflectance`. One RayHit per fan ray.
std::vector<RayHit> shell_hits(const RayFan& fan, double distance_m, double bearing_rad,
                               double radius_m, double reflectance, double max_range_m);

/// Mean reading R (counts, not clamped) of sensor parameters `p` with fan `fan` facing the shell
/// described above: mean_ray_reading over shell_hits.
double shell_mean_reading(const IrRayParameters& p, const RayFan& fan, double distance_m,
                          double bearing_rad, double radius_m, double reflectance,
                          double max_range_m);

/// Mean reading R (counts, not clamped) of sensor parameters `p` with fan `fan` facing the sheet
/// described above: mean_ray_reading over flat_sheet_hits.
double flat_sheet_mean_reading(const IrRayParameters& p, const RayFan& fan, double distance_m,
                               double sheet_angle_rad, double reflectance, double max_range_m);

}  // namespace foresight
