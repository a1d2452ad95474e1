#pragma once
// Facts about an arena's geometry that simulators check before they run: how close the wall
// comes to the centre, whether it is the closed circle the kinematic models assume, and the
// planar footprints of upright obstacles.
#include <string>
#include <vector>

#include "foresight/core/pose.hpp"
#include "foresight/model/arena.hpp"

namespace foresight {

/// The smallest horizontal distance from the arena's vertical axis to any point of any wall
/// triangle (not only its vertices): no wall point is nearer the centre than this.
double wall_clearance_m(const Arena& arena);

/// Throws InputError (naming the arena file and `fidelity_name`) unless the wall is what a
/// kinematic model assumes: a closed circle of radius arena.radius_m (panels covering every
/// azimuth, no wall point more than 0.1 mm inside that circle).
void require_circular_wall(const Arena& arena, const std::string& fidelity_name);

/// The planar footprint of an upright box or cylinder, for the kinematic models' collisions.
struct ObstacleFootprint {
  std::string name;
  bool box = true;
  double cx_m = 0.0, cy_m = 0.0;          ///< centre
  double ux = 1.0, uy = 0.0;              ///< box: its x axis in W (unit)
  double half_x_m = 0.0, half_y_m = 0.0;  ///< box: half edge lengths
  double radius_m = 0.0;                  ///< cylinder
  double z_min_m = 0.0, z_max_m = 0.0;

  /// Signed distance from (x, y) to the footprint's boundary (negative inside), and in (nx, ny)
  /// the outward unit direction along which (x, y) leaves it the shortest way.
  double distance(double x, double y, double& nx, double& ny) const;
};

/// Footprints of the obstacles a body of height `body_height_m` can meet. Throws InputError
/// naming the arena and `fidelity_name` for an obstacle a planar model cannot represent (a mesh,
/// or a tilted box or cylinder) that reaches into the body's height.
std::vector<ObstacleFootprint> obstacle_footprints(const Arena& arena, double body_height_m,
                                                   const std::string& fidelity_name);

/// Pushes a round body of radius `radius_m` centred at `pose` out of every footprint it
/// overlaps, along the shortest way out (the body slides along obstacles as it does along the
/// wall). Returns whether it moved it.
bool push_out_of_obstacles(const std::vector<ObstacleFootprint>& footprints, double radius_m,
                           Pose2& pose);

}  // namespace foresight

namespace foresight {

/// The smallest horizontal distance from the vertical line through (x, y) to the triangles of
/// `mesh` whose height range overlaps [z_lo_m, z_hi_m] (INFINITY when none does).
double horizontal_distance_m(const TriangleMesh& mesh, double x_m, double y_m, double z_lo_m,
                             double z_hi_m);

}  // namespace foresight
