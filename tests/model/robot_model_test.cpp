#include "foresight/model/robot_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <regex>

#include "foresight/core/error.hpp"
#include "foresight/model/arena.hpp"
#include "foresight/model/scene.hpp"
#include "io/shipped_files.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

std::string shipped_urdf() { return shipped_path("models/epuck/epuck.urdf"); }

TEST(RobotUrdf, ReadsTheShippedEpuckGeometry) {
  const RobotModel r = load_robot(shipped_urdf());
  EXPECT_NEAR(r.wheel_radius_m, 0.0205, 1e-12);
  EXPECT_NEAR(r.wheel_separation_m, 0.053, 1e-12);
  EXPECT_NEAR(r.body_radius_m, 0.035, 1e-6);  // from the body mesh (6 decimals), through assimp
  EXPECT_NEAR(r.body_height_m, 0.048, 1e-9);
  EXPECT_GT(r.body_mesh.triangles.size(), 100u);
  // The sensor poses of ../shared/spec/epuck.md.
  const double x[] = {0.030, 0.022, 0.0, -0.030, -0.030, 0.0, 0.022, 0.030};
  const double y[] = {-0.010, -0.025, -0.031, -0.015, 0.015, 0.031, 0.025, 0.010};
  const double deg[] = {-17.2, -45.9, -90.0, -151.5, 151.2, 90.0, 45.8, 17.1};
  for (int i = 0; i < kIrSensorCount; ++i) {
    EXPECT_NEAR(r.ir[i].x_m, x[i], 1e-12) << i;
    EXPECT_NEAR(r.ir[i].y_m, y[i], 1e-12) << i;
    EXPECT_NEAR(r.ir[i].z_m, 0.033, 1e-12) << i;
    EXPECT_NEAR(r.ir[i].heading_rad * 180.0 / M_PI, deg[i], 1e-4) << i;
  }
}

TEST(ArenaUrdf, ReadsTheCircularWallAndItsSurfaces) {
  const Arena a = load_arena(shipped_path("models/arena/arena.urdf"));
  EXPECT_NEAR(a.radius_m, 0.4, 1e-6);
  EXPECT_NEAR(a.wall_height_m, 0.05, 1e-9);
  ASSERT_EQ(a.panels.size(), 2u);
  const auto deg = [](double d) { return d * M_PI / 180.0; };
  EXPECT_EQ(a.surface_at(deg(0)), "arena_wall");
  EXPECT_EQ(a.surface_at(deg(199)), "arena_wall");
  EXPECT_EQ(a.surface_at(deg(201)), "grey_panel");
  EXPECT_EQ(a.surface_at(deg(230)), "grey_panel");
  EXPECT_EQ(a.surface_at(deg(-130)), "grey_panel");  // 230 deg, wrapped
  EXPECT_EQ(a.surface_at(deg(259)), "grey_panel");
  EXPECT_EQ(a.surface_at(deg(261)), "arena_wall");
}

/// Copies the shipped e-puck URDF into a scratch directory with one text substitution.
std::string edited_urdf(const test::ScratchDir& dir, const std::string& from, const std::string& to,
                        bool copy_mesh = true) {
  std::string text = test::read_file(shipped_urdf());
  text = std::regex_replace(text, std::regex(from), to);
  if (copy_mesh) {
    std::filesystem::create_directories(dir.file("meshes"));
    dir.write("meshes/body.obj", test::read_file(shipped_path("models/epuck/meshes/body.obj")));
  }
  return dir.write("robot.urdf", text);
}

void expect_refused(const std::string& path, const std::string& fragment) {
  try {
    load_robot(path);
    FAIL() << "accepted " << path;
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(fragment), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << "message is one line: " << m;
  }
}

TEST(RobotUrdf, RefusesAMissingFile) {
  expect_refused("/nonexistent/robot.urdf", "/nonexistent/robot.urdf: file not found");
}

TEST(RobotUrdf, RefusesMalformedXml) {
  test::ScratchDir dir;
  expect_refused(edited_urdf(dir, "</robot>", "</robt>"), "robot.urdf: malformed URDF");
  expect_refused(dir.write("junk.urdf", "not xml at all"), "junk.urdf: malformed URDF");
}

TEST(RobotUrdf, RefusesJointsThatLoop) {
  // A joint whose child is its own parent (the fuzzer's find). urdfdom gives a model rooted at
  // the link left without a parent; the loader refuses it (and breaks the loop of its links).
  test::ScratchDir dir;
  expect_refused(edited_urdf(dir, "<child link=\"ir1\"/>", "<child link=\"base_link\"/>"),
                 "robot.urdf: malformed URDF: its joints form a loop");
  // Two links each the other's child: no root at all, urdfdom gives no model.
  expect_refused(
      edited_urdf(dir, "<parent link=\"base_link\"/>\n    <child link=\"ir1\"/>",
                  "<parent link=\"ir1\"/>\n    <child link=\"base_link\"/>\n  </joint>\n"
                  "  <joint name=\"back\" type=\"fixed\">\n    <parent link=\"base_link\"/>\n"
                  "    <child link=\"ir1\"/>"),
      "robot.urdf: malformed URDF");
}

TEST(RobotUrdf, PercentSignsInTheFileAreNeverFormatted) {
  // urdfdom hands some attribute text to printf-style logging; "%n" there once crashed the loader.
  const std::string evil = "%s%s%s%s%s%s%s%s%n%n";
  const char* where[][2] = {{"xyz=\"0 0 0.025\"", "xyz=\"EVIL 0 0.025\""},
                            {"rpy=\"0 0 0\"", "rpy=\"EVIL 0 0\""},
                            {"radius=\"0.0205\"", "radius=\"EVIL\""},
                            {"type=\"continuous\"", "type=\"EVIL\""}};
  for (const auto& w : where) {
    test::ScratchDir dir;
    const std::string to = std::regex_replace(std::string(w[1]), std::regex("EVIL"), evil);
    const std::string urdf = edited_urdf(dir, w[0], to);
    ASSERT_NE(test::read_file(urdf).find(evil), std::string::npos) << w[0];
    expect_refused(urdf, "robot.urdf: malformed URDF");
  }
}

TEST(RobotUrdf, RefusesAMissingMesh) {
  test::ScratchDir dir;
  expect_refused(edited_urdf(dir, "x", "x", /*copy_mesh=*/false), "body.obj: mesh file not found");
}

TEST(RobotUrdf, RefusesAnEmptyMesh) {
  test::ScratchDir dir;
  const std::string urdf = edited_urdf(dir, "x", "x");
  dir.write("meshes/body.obj", "# nothing here\n");
  expect_refused(urdf, "body.obj");
}

TEST(RobotUrdf, RefusesMissingSensorsAndWheels) {
  test::ScratchDir a, b;
  expect_refused(edited_urdf(a, "\"ir5\"", "\"irX\""), "missing IR sensor link 'ir5'");
  expect_refused(edited_urdf(b, "type=\"continuous\"", "type=\"fixed\""), "expected 2 wheels");
}

TEST(RobotUrdf, RefusesMillimetresForMetres) {
  test::ScratchDir dir;
  expect_refused(edited_urdf(dir, "radius=\"0.0205\"", "radius=\"20.5\""), "units must be metres");
}

TEST(ArenaUrdf, RefusesAWallWithoutASurface) {
  test::ScratchDir dir;
  std::string text = test::read_file(shipped_path("models/arena/arena.urdf"));
  text = std::regex_replace(text, std::regex("<material name=\"grey_panel\">.*</material>"), "");
  text = std::regex_replace(text, std::regex("meshes/"), shipped_path("models/arena/meshes/"));
  try {
    load_arena(dir.write("arena.urdf", text));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("names no surface material"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace foresight
