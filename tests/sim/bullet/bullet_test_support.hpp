#pragma once
// Scenes for the Bullet-backed fidelities' tests. Until the shipped calibration has an `ir_ray`
// section, the ray model's parameters are IrRayModel's defaults (plus a reflectance for the
// grey panel): a stand-in, good for testing the machinery, not a calibrated robot.
#include <gtest/gtest.h>

#include <algorithm>
#include <initializer_list>
#include <iterator>
#include <string>
#include <utility>

#include "foresight/model/calibration.hpp"
#include "foresight/model/scene.hpp"
#include "foresight/sensor/ir_ray_model.hpp"

namespace foresight::test {

/// The ray model the tests use when the shipped calibration has none.
inline IrRayModel stand_in_ray_model() {
  IrRayModel m;
  m.reflectance["grey_panel"] = 0.5;
  return m;
}

/// `p` with the parameters named as in calibration files (kIrRayFields' keys) set to the values
/// given; an unknown key is a test failure.
inline IrRayParameters with_ray_fields(
    IrRayParameters p, std::initializer_list<std::pair<std::string, double>> values) {
  for (const auto& [key, value] : values) {
    const auto field = std::find_if(std::begin(kIrRayFields), std::end(kIrRayFields),
                                    [&](const IrRayField& f) { return key == f.key; });
    if (field == std::end(kIrRayFields)) {
      ADD_FAILURE() << "no ray model parameter '" << key << "'";
      continue;
    }
    p.*(field->member) = value;
  }
  return p;
}

/// The shipped scene with fidelity `fidelity` (a preset or a .yaml file), with a ray model.
inline Scene scene_with_ray_model(const std::string& fidelity, const std::string& arena_urdf = "") {
  Scene s = load_scene(SceneFiles{"", arena_urdf, "", fidelity});
  if (!s.calibration.has_ir_ray) {
    s.calibration.has_ir_ray = true;
    s.calibration.ir_ray = stand_in_ray_model();
  }
  return s;
}

}  // namespace foresight::test

#include <cmath>

#include "foresight/model/arena.hpp"

namespace foresight::test {

/// An upright box obstacle of `size_m` centred at (x, y) on the floor, turned by `yaw_rad`.
inline Obstacle box_obstacle(const std::string& name, const std::string& surface,
                             const std::array<double, 3>& size_m, double x_m, double y_m,
                             double yaw_rad, double z_bottom_m = 0.0) {
  Obstacle o;
  o.name = name;
  o.surface = surface;
  o.shape = ObstacleShape::box;
  o.box_size_m = size_m;
  o.position_m = {x_m, y_m, z_bottom_m + size_m[2] / 2};
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  o.rotation = {{{c, -s, 0.0}, {s, c, 0.0}, {0.0, 0.0, 1.0}}};
  o.mesh = box_surface(size_m);
  for (auto& v : o.mesh.vertices_m)
    v = {x_m + c * v[0] - s * v[1], y_m + s * v[0] + c * v[1], o.position_m[2] + v[2]};
  return o;
}

/// An upright cylinder obstacle standing on the floor at (x, y).
inline Obstacle cylinder_obstacle(const std::string& name, const std::string& surface,
                                  double radius_m, double height_m, double x_m, double y_m) {
  Obstacle o;
  o.name = name;
  o.surface = surface;
  o.shape = ObstacleShape::cylinder;
  o.cylinder_radius_m = radius_m;
  o.cylinder_length_m = height_m;
  o.position_m = {x_m, y_m, height_m / 2};
  o.mesh = cylinder_surface(radius_m, height_m, 1e-5);
  for (auto& v : o.mesh.vertices_m) v = {x_m + v[0], y_m + v[1], height_m / 2 + v[2]};
  return o;
}

/// The shipped scene with fidelity `fidelity` and a ray model, with two obstacles of surface
/// `test_board` (reflectance 0.8): an upright box at (0.1, 0.05) and a cylinder at (-0.15, -0.1).
inline Scene scene_with_test_obstacles(const std::string& fidelity) {
  Scene scene = scene_with_ray_model(fidelity);
  scene.calibration.ir_ray.reflectance["test_board"] = 0.8;
  scene.arena.obstacles.push_back(
      box_obstacle("board", "test_board", {0.05, 0.02, 0.05}, 0.1, 0.05, 0.4));
  scene.arena.obstacles.push_back(cylinder_obstacle("post", "test_board", 0.02, 0.05, -0.15, -0.1));
  return scene;
}

}  // namespace foresight::test
