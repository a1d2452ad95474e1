// The Bullet-backed fidelities through the command: every verb takes every preset, the dynamic
// prediction against the recorded robot, and the bad input of ray models, arenas and fidelity
// files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>

#include "foresight/track/motive_csv.hpp"
#include "io/shipped_files.hpp"
#include "sim/bullet/bullet_test_support.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

using test::BadCase;
using test::run_foresight;

/// A calibration with a ray model: the shipped one when it has its `ir_ray` section, else the
/// shipped one with the stand-in ray model, written to `dir`.
std::string ray_calibration(const test::ScratchDir& dir) {
  Calibration c = load_calibration(shipped_path("calibration/epuck.yaml"));
  if (c.has_ir_ray) return c.source;
  c.has_ir_ray = true;
  c.ir_ray = test::stand_in_ray_model();
  return dir.write("ray.yaml", format_calibration_yaml(c));
}

TEST(DynamicCli, FiveSecondPredictionLandsWithin10mmOfTheRecordedHealthyRepeats) {
  int runs = 0;
  const std::array<double, 2> observed = test::healthy_repeats_mean_at(5.0, runs);
  ASSERT_GE(runs, 3);
  test::ScratchDir dir;
  const auto r = run_foresight(
      "predict --fidelity dynamic --pose 0.2,-0.2,45 --horizon 5 --samples 100 --json "
      "--calibration " +
      ray_calibration(dir));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double x = j["mean_m"][0], y = j["mean_m"][1];
  const double error_m = std::hypot(x - observed[0], y - observed[1]);
  RecordProperty("endpoint_error_m", std::to_string(error_m));
  EXPECT_LT(error_m, 0.010) << "predicted (" << x << ", " << y << "), observed (" << observed[0]
                            << ", " << observed[1] << ") over " << runs << " runs";
  EXPECT_GT(std::hypot(x - 0.2, y + 0.2), 0.1);  // it drove about 13 cm
  EXPECT_EQ(j["fidelity"], "dynamic");
  EXPECT_EQ(j["fidelity_settings"]["dynamics"], "rigid_body");
}

TEST(DynamicCli, EveryVerbTakesEveryPresetAndFidelityFiles) {
  test::ScratchDir dir;
  const std::string cal = " --calibration " + ray_calibration(dir);
  const std::string file =
      dir.write("f.yaml", "preset: dynamic\nsensor: lookup\nsubsteps: 3\nreading_noise: false\n");
  for (const std::string& fidelity :
       {std::string("minimal"), std::string("raycast"), std::string("dynamic"), file}) {
    const auto p = run_foresight(
        "predict --pose 0.1,0.1,30 --horizon 1 --samples 4 --json --fidelity " + fidelity + cal);
    ASSERT_EQ(p.exit_code, 0) << fidelity << ": " << p.err;
    EXPECT_EQ(nlohmann::json::parse(p.out)["fidelity"], fidelity);
    const auto s = run_foresight("simulate --pose 0.1,0.1,30 --duration 1 --json --fidelity " +
                                 fidelity + cal);
    ASSERT_EQ(s.exit_code, 0) << fidelity << ": " << s.err;
    EXPECT_GT(nlohmann::json::parse(s.out)["final_pose"][0].get<double>(), 0.11) << fidelity;
  }
  const auto j = nlohmann::json::parse(
      run_foresight("predict --pose 0,0,0 --horizon 1 --samples 2 --json --fidelity " + file + cal)
          .out);
  EXPECT_EQ(j["fidelity_settings"]["sensor"], "lookup");
  EXPECT_EQ(j["fidelity_settings"]["substeps"], 3);
  EXPECT_EQ(j["fidelity_settings"]["rays_per_sensor"], 7);  // from the preset
  EXPECT_EQ(j["fidelity_settings"]["reading_noise"], false);
}

/// An arena URDF in `dir` with the shipped walls and `links` (URDF text) added.
std::string arena_with(const test::ScratchDir& dir, const std::string& links) {
  std::string text = test::read_file(shipped_path("models/arena/arena.urdf"));
  text = std::regex_replace(text, std::regex("meshes/"), shipped_path("models/arena/meshes/"));
  text = std::regex_replace(text, std::regex("</robot>"), links + "</robot>");
  return dir.write("arena.urdf", text);
}

std::string obstacle_link(const std::string& name, const std::string& geometry,
                          const std::string& material) {
  return "<link name='" + name + "'><visual><origin xyz='0.1 0.1 0.025'/><geometry>" + geometry +
         "</geometry><material name='" + material +
         "'><color rgba='1 1 1 1'/></material></visual><collision><origin xyz='0.1 0.1 "
         "0.025'/><geometry>" +
         geometry + "</geometry></collision></link><joint name='" + name +
         "_joint' type='fixed'><parent link='floor'/><child link='" + name + "'/></joint>";
}

class BadBulletInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadBulletInput, ExitsTwoWithOneLineNamingTheFileAndNoOutput) {
  test::ScratchDir dir;
  std::filesystem::create_directories(dir.file("meshes"));
  dir.write("unknown_key.yaml", "preset: dynamic\nsubstep: 2\n");
  dir.write("wrong_type.yaml", "preset: raycast\nrays_per_sensor: many\n");
  dir.write("out_of_range.yaml", "preset: dynamic\nsubsteps: 500\n");
  dir.write("bad_dt.yaml", "preset: dynamic\ndt_s: 0.003\n");
  dir.write("bad_dynamics.yaml", "dynamics: soft_body\n");
  Calibration c = load_calibration(shipped_path("calibration/epuck.yaml"));
  c.has_ir_ray = false;
  dir.write("no_ray.yaml", format_calibration_yaml(c));
  c.has_ir_ray = true;
  c.ir_ray = test::stand_in_ray_model();
  dir.write("ray.yaml", format_calibration_yaml(c));
  // Arenas: an obstacle of a surface with no reflectance; a sphere; a missing obstacle mesh.
  test::ScratchDir a1, a2, a3, a4;
  std::filesystem::copy_file(
      arena_with(a1, obstacle_link("crate", "<box size='0.05 0.05 0.05'/>", "mystery_paint")),
      dir.file("paint.urdf"));
  std::filesystem::copy_file(
      arena_with(a2, obstacle_link("ball", "<sphere radius='0.03'/>", "arena_wall")),
      dir.file("ball.urdf"));
  std::filesystem::copy_file(
      arena_with(a3, obstacle_link("obstacle_rock",
                                   "<mesh filename='" + dir.file("meshes/rock.obj") + "'/>",
                                   "arena_wall")),
      dir.file("rock.urdf"));
  std::filesystem::copy_file(
      arena_with(a4, obstacle_link("crate", "<box size='0.05 0.05 0.05'/>", "arena_wall")),
      dir.file("crate.urdf"));
  // Robots: the body mesh missing, or empty.
  const std::string robot = test::read_file(shipped_path("models/epuck/epuck.urdf"));
  dir.write("no_mesh.urdf", robot);
  dir.write("robot/empty.urdf", "");
  std::filesystem::create_directories(dir.file("robot/meshes"));
  dir.write("robot/empty.urdf", robot);
  dir.write("robot/meshes/body.obj", "# no faces\nv 0 0 0\n");
  // --json too: a refusal prints no JSON either.
  test::expect_bad_input_refused(dir, std::string(GetParam().args) + " --json",
                                 GetParam().fragment);
}

INSTANTIATE_TEST_SUITE_P(
    Fidelities, BadBulletInput,
    ::testing::Values(
        BadCase{"predict --pose 0,0,0 --horizon 1 --fidelity DIR/unknown_key.yaml",
                "unknown_key.yaml:2: unknown key 'substep'"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --fidelity DIR/wrong_type.yaml",
                "wrong_type.yaml:2: rays_per_sensor must be"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --fidelity DIR/out_of_range.yaml",
                "out_of_range.yaml:2: substeps = 500 is outside"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --fidelity DIR/bad_dt.yaml",
                "bad_dt.yaml: dt_s must divide"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --fidelity DIR/bad_dynamics.yaml",
                "bad_dynamics.yaml:1: dynamics must be one of"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --fidelity raycast --calibration DIR/no_ray.yaml",
                "no_ray.yaml: fidelity raycast uses the ray IR model, but this calibration has no "
                "ir_ray section"},
        BadCase{
            "simulate --pose 0,0,0 --duration 1 --fidelity dynamic --calibration DIR/no_ray.yaml",
            "no ir_ray section"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --fidelity raycast --calibration DIR/ray.yaml "
                "--arena DIR/paint.urdf",
                "ray.yaml: surface 'mystery_paint' of obstacle 'crate'"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --fidelity dynamic --calibration DIR/ray.yaml "
                "--arena DIR/paint.urdf",
                "has no reflectance"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --arena DIR/crate.urdf",
                "crate.urdf: fidelity minimal cannot represent obstacles"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --arena DIR/ball.urdf",
                "ball.urdf: obstacle 'ball': only box, cylinder and mesh obstacles"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --fidelity dynamic --arena DIR/rock.urdf",
                "rock.obj: mesh file not found"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --fidelity dynamic --calibration DIR/ray.yaml "
                "--robot DIR/no_mesh.urdf",
                "body.obj: mesh file not found"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --fidelity dynamic --calibration DIR/ray.yaml "
                "--robot DIR/robot/empty.urdf",
                "body.obj: mesh holds no triangles"}));

}  // namespace
}  // namespace foresight
