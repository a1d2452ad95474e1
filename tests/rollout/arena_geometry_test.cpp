// Arenas with obstacles: loading them from URDF, the geometry simulators check, and what the
// kinematic fidelities do with them.
#include "rollout/arena_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <regex>

#include "foresight/model/arena.hpp"
#include "foresight/model/scene.hpp"
#include "io/shipped_files.hpp"
#include "sim/kinematic_simulator.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

using test::error_of;

const Obstacle& named(const Arena& a, const std::string& name) {
  for (const Obstacle& o : a.obstacles)
    if (o.name == name) return o;
  throw std::runtime_error("no obstacle " + name);
}

TEST(ArenaObstacles, TheExampleArenaHoldsABoxACylinderAndAMesh) {
  const Arena a = load_arena(shipped_path("models/arena/arena_with_obstacles.urdf"));
  const Arena plain = load_arena(shipped_path("models/arena/arena.urdf"));
  ASSERT_EQ(a.panels.size(), plain.panels.size());  // the walls are read as before
  EXPECT_DOUBLE_EQ(a.radius_m, plain.radius_m);
  EXPECT_EQ(a.surface_at(230 * M_PI / 180), "grey_panel");
  ASSERT_EQ(a.obstacles.size(), 3u);
  const Obstacle& box = named(a, "box_1");
  EXPECT_EQ(box.shape, ObstacleShape::box);
  EXPECT_EQ(box.surface, "arena_wall");
  EXPECT_DOUBLE_EQ(box.box_size_m[0], 0.08);
  EXPECT_NEAR(box.position_m[0], -0.15, 1e-12);
  EXPECT_NEAR(box.position_m[2], 0.025, 1e-12);
  EXPECT_NEAR(std::atan2(box.rotation[1][0], box.rotation[0][0]), M_PI / 6, 1e-7);
  EXPECT_TRUE(box.upright());
  EXPECT_EQ(box.mesh.triangles.size(), 12u);
  const Obstacle& post = named(a, "post_1");
  EXPECT_EQ(post.shape, ObstacleShape::cylinder);
  EXPECT_EQ(post.surface, "grey_panel");
  EXPECT_DOUBLE_EQ(post.cylinder_radius_m, 0.03);
  const Obstacle& prism = named(a, "obstacle_prism");
  EXPECT_EQ(prism.shape, ObstacleShape::mesh);
  EXPECT_EQ(prism.mesh.triangles.size(), 8u);
  for (const auto& v : prism.mesh.vertices_m)
    EXPECT_LT(std::hypot(v[0] + 0.2, v[1] + 0.15), 0.035);  // placed by its origin
}

TEST(ArenaObstacles, PrimitiveSurfacesAreClosedAndTight) {
  const TriangleMesh box = box_surface({0.1, 0.2, 0.3});
  double volume = 0.0;  // of the closed, outward-wound surface, by the divergence theorem
  for (const auto& t : box.triangles) {
    const auto &a = box.vertices_m[t[0]], &b = box.vertices_m[t[1]], &c = box.vertices_m[t[2]];
    volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
               a[2] * (b[0] * c[1] - b[1] * c[0])) /
              6.0;
  }
  EXPECT_NEAR(volume, 0.1 * 0.2 * 0.3, 1e-15);
  const TriangleMesh cyl = cylinder_surface(0.05, 0.1, 1e-5);
  double inner = INFINITY, outer = 0.0;
  for (const auto& t : cyl.triangles) {
    // The middle of each side face's base edge is the face's point nearest the axis.
    const auto &a = cyl.vertices_m[t[0]], &b = cyl.vertices_m[t[1]];
    if (a[2] != b[2] || std::hypot(a[0], a[1]) < 0.01 || std::hypot(b[0], b[1]) < 0.01) continue;
    inner = std::min(inner, std::hypot((a[0] + b[0]) / 2, (a[1] + b[1]) / 2));
    outer = std::max(outer, std::hypot(a[0], a[1]));
  }
  EXPECT_NEAR(outer, 0.05, 1e-15);
  EXPECT_GT(inner, 0.05 - 1e-5);
}

/// The shipped arena with link `name`, of URDF body `body`, added, in `dir`.
std::string arena_with(const test::ScratchDir& dir, const std::string& name,
                       const std::string& body) {
  std::string text = test::read_file(shipped_path("models/arena/arena.urdf"));
  text = std::regex_replace(text, std::regex("meshes/"), shipped_path("models/arena/meshes/"));
  text = std::regex_replace(
      text, std::regex("</robot>"),
      "<link name='" + name + "'>" + body +
          "</link><joint name='j' type='fixed'><parent link='floor'/><child link='" + name +
          "'/></joint></robot>");
  return dir.write("arena.urdf", text);
}

TEST(ArenaObstacles, BadObstaclesAreRefusedNamingTheFile) {
  test::ScratchDir dir;
  const auto refused = [&](const std::string& name, const std::string& body,
                           const std::string& fragment) {
    const std::string m = error_of([&] { load_arena(arena_with(dir, name, body)); });
    EXPECT_NE(m.find(fragment), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  };
  refused("thing", "<collision><geometry><box size='0.1 0.1 0.1'/></geometry></collision>",
          "arena.urdf: obstacle link 'thing' names no surface material");
  refused(
      "thing",
      "<visual><geometry><sphere radius='0.1'/></geometry><material name='arena_wall'/></visual>"
      "<collision><geometry><sphere radius='0.1'/></geometry></collision>",
      "arena.urdf: obstacle 'thing': only box, cylinder and mesh obstacles are supported");
  refused(
      "thing",
      "<visual><geometry><box size='0.1 0 0.1'/></geometry><material name='arena_wall'/></visual>"
      "<collision><geometry><box size='0.1 0 0.1'/></geometry></collision>",
      "box size 0 m must be in (0, 100]");
  refused("thing",
          "<visual><geometry><mesh filename='" + dir.file("absent.obj") +
              "'/></geometry><material name='arena_wall'/></visual>"
              "<collision><geometry><mesh filename='" +
              dir.file("absent.obj") + "'/></geometry></collision>",
          "absent.obj: mesh file not found");  // a mesh link not named obstacle...: a wall panel
  dir.write("empty.obj", "# no faces\nv 0 0 0\nv 1 0 0\n");
  refused("obstacle_x",
          "<visual><geometry><mesh filename='" + dir.file("empty.obj") +
              "'/></geometry><material name='arena_wall'/></visual>"
              "<collision><geometry><mesh filename='" +
              dir.file("empty.obj") + "'/></geometry></collision>",
          "empty.obj: mesh holds no triangles");
}

Scene kinematic_scene(const std::string& preset) {
  Scene s = load_scene(SceneFiles{"", "", "", preset});
  if (!s.calibration.has_ir_ray) {
    s.calibration.has_ir_ray = true;
    s.calibration.ir_ray.reflectance["grey_panel"] = 0.5;
  }
  s.fidelity.reading_noise = false;
  s.fidelity.wheel_noise = false;
  return s;
}

TEST(ArenaObstacles, KinematicFidelitiesSayWhatTheyCannotRepresent) {
  Scene minimal = kinematic_scene("minimal");
  minimal.arena = load_arena(shipped_path("models/arena/arena_with_obstacles.urdf"));
  std::string m = error_of([&] { KinematicSimulator sim(minimal); });
  EXPECT_NE(m.find("arena_with_obstacles.urdf: fidelity minimal cannot represent obstacles (this "
                   "arena has 3"),
            std::string::npos)
      << m;
  Scene raycast = kinematic_scene("raycast");
  raycast.arena = minimal.arena;
  m = error_of([&] { KinematicSimulator sim(raycast); });
  EXPECT_NE(
      m.find("fidelity raycast (kinematic dynamics) cannot represent obstacle 'obstacle_prism'"),
      std::string::npos)
      << m;
  // A square wall is not the circle the kinematic models assume.
  Scene square = kinematic_scene("raycast");
  square.arena.source = "square.urdf";
  TriangleMesh wall;  // four vertical sides of a 0.6 m square, 0.05 m high
  for (int k = 0; k < 4; ++k) {
    const double a = k * M_PI / 2, b = a + M_PI / 2, r = std::hypot(0.3, 0.3);
    const int base = static_cast<int>(wall.vertices_m.size());
    for (double angle : {a + M_PI / 4, b + M_PI / 4})
      for (double z : {0.0, 0.05})
        wall.vertices_m.push_back({r * std::cos(angle), r * std::sin(angle), z});
    wall.triangles.push_back({base, base + 2, base + 3});
    wall.triangles.push_back({base, base + 3, base + 1});
  }
  square.arena.panels = {WallPanel{"arena_wall", -M_PI, M_PI, wall}};
  square.arena.radius_m = std::hypot(0.3, 0.3);
  m = error_of([&] { KinematicSimulator sim(square); });
  EXPECT_NE(m.find("square.urdf: fidelity raycast models the wall as a circle of radius 0.424264 "
                   "m, but this arena's wall comes within 0.3 m"),
            std::string::npos)
      << m;
  // A wall with a gap.
  Scene gap = kinematic_scene("minimal");
  gap.arena.panels.pop_back();  // the grey panel
  m = error_of([&] { KinematicSimulator sim(gap); });
  EXPECT_NE(m.find("leaves a gap"), std::string::npos) << m;
}

TEST(ArenaObstacles, RaycastKeepsTheBodyOutOfUprightBoxesAndCylinders) {
  Scene scene = kinematic_scene("raycast");
  scene.arena = load_arena(shipped_path("models/arena/arena_with_obstacles.urdf"));
  scene.arena.obstacles.erase(scene.arena.obstacles.begin() + 1);  // the prism
  scene.controller = std::make_shared<test::ConstantController>(WheelCommand{400, 400});
  const KinematicSimulator sim(scene);
  const double r = scene.robot.body_radius_m;
  const std::vector<ObstacleFootprint> footprints =
      obstacle_footprints(scene.arena, scene.robot.body_height_m, "test");
  ASSERT_EQ(footprints.size(), 2u);
  // Towards the box (at -0.15, 0.15) and towards the post (at 0, 0.25).
  for (const Pose2& start : {Pose2{0.0, 0.0, 3 * M_PI / 4}, Pose2{0.0, 0.05, M_PI / 2}}) {
    std::vector<TraceRow> trace;
    sim.rollout(start, 500, 1, 0, &trace);
    double closest = INFINITY;
    for (const TraceRow& t : trace)
      for (const ObstacleFootprint& f : footprints) {
        double nx, ny;
        closest = std::min(closest, f.distance(t.pose.x_m, t.pose.y_m, nx, ny));
      }
    EXPECT_GT(closest, r - 1e-9);
    EXPECT_LT(closest, r + 1e-9);  // it reached one and slid along it
  }
  EXPECT_NE(error_of([&] {
              sim.check_start({0.0, 0.25, 0.0});
            }).find("overlaps obstacle 'post_1'"),
            std::string::npos);
  EXPECT_NO_THROW(sim.check_start({0.1, -0.1, 0.0}));
}

TEST(ArenaGeometry, WallClearanceIsTheNearestWallPoint) {
  const Arena a = load_arena(shipped_path("models/arena/arena.urdf"));
  // The inner wall is a polygon of 1-degree sides with its corners on the 0.4 m circle.
  EXPECT_NEAR(wall_clearance_m(a), 0.4 * std::cos(M_PI / 360), 1e-6);
  EXPECT_NEAR(horizontal_distance_m(a.panels[0].mesh, 0.0, 0.0, 0.0, 0.05), wall_clearance_m(a),
              0.01);
  EXPECT_EQ(horizontal_distance_m(a.panels[0].mesh, 0.0, 0.0, 0.06, 0.1),
            INFINITY);  // above the wall
}

}  // namespace
}  // namespace foresight
