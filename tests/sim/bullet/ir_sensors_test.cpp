// The ray-cast IR sensors (src/rollout/ir_sensors.hpp, scenery.hpp): geometry against
// analytic values, reflectance, obstacles, agreement with the lookup model, refresh.
#include "rollout/ir_sensors.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "foresight/core/rng.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "sim/bullet/bullet_test_support.hpp"
#include "sim/bullet/scenery.hpp"
#include "sim/kinematic_simulator.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

using test::error_of;

constexpr int kSensor = 7;  // IR7: front left, heading 17.1 degrees

/// The plain ray response of foresight/sensor/ir_ray_model.hpp (falloff shape n = 1 and no knee
/// shrinking, IrRayParameters' defaults), written out here independently of the library.
double plain_signal(const IrRayParameters& p, double d, double cos_incidence, double rho) {
  return rho * std::pow(cos_incidence, p.angle_exponent) *
         std::pow(1.0 + d / p.falloff_distance_m, -p.falloff_exponent);
}

/// A scene near the arena centre with a flat white face (a box obstacle's -x side) at x = 0.1.
struct FlatWall {
  Scene scene;
  double face_x_m = 0.1;

  explicit FlatWall(double reflectance, int rays) {
    scene = test::scene_with_ray_model("raycast");
    scene.fidelity.rays_per_sensor = rays;
    scene.fidelity.reading_noise = false;
    scene.calibration.ir_ray = test::stand_in_ray_model();
    IrRayParameters& p = scene.calibration.ir_ray.sensors[kSensor];
    p = test::with_ray_fields(p, {{"gain_counts", 3000.0},
                                  {"offset_counts", 40.0},
                                  {"falloff_distance_m", 0.012},
                                  {"falloff_exponent", 2.5},
                                  {"angle_exponent", 1.4},
                                  {"beam_sd_rad", 0.15},
                                  {"mounting_error_rad", 0.03}});
    scene.calibration.ir_ray.reflectance["test_board"] = reflectance;
    scene.arena.obstacles.push_back(
        test::box_obstacle("board", "test_board", {0.02, 0.4, 0.05}, face_x_m + 0.01, 0.0, 0.0));
  }

  /// The body pose that puts IR7's mounting point at distance `d_m` from the face and its
  /// nominal axis at `alpha_rad` from the face's normal.
  RigidTransform pose(double d_m, double alpha_rad) const {
    const IrMount& m = scene.robot.ir[kSensor];
    const double theta = alpha_rad - m.heading_rad;
    const double c = std::cos(theta), s = std::sin(theta);
    const Pose2 p{face_x_m - d_m - (c * m.x_m - s * m.y_m), -(s * m.x_m + c * m.y_m), theta};
    return RigidTransform::planar(p);
  }

  /// The analytic mean reading of IR7 at distance d and angle alpha.
  double analytic(double d_m, double alpha_rad, double rho) const {
    const IrRayParameters& p = scene.calibration.ir_ray.sensors[kSensor];
    const int n = scene.fidelity.rays_per_sensor;
    double sum_w = 0.0, sum = 0.0;
    for (int j = 0; j < n; ++j) {
      const double phi = n == 1 ? 0.0 : p.beam_sd_rad * (-2.0 + 4.0 * j / (n - 1));
      const double w = std::exp(-phi * phi / (2 * p.beam_sd_rad * p.beam_sd_rad));
      const double beta = alpha_rad + phi + p.mounting_error_rad;  // the ray against the normal
      const double along = d_m / std::cos(beta);
      sum_w += w;
      if (along <= scene.calibration.ir_ray.max_range_m)
        sum += w * plain_signal(p, along, std::cos(beta), rho);
    }
    return p.offset_counts + p.gain_counts * sum / sum_w;
  }
};

TEST(IrRaySensors, FlatWallReadingMatchesItsAnalyticValue) {
  const FlatWall wall(1.0, 7);
  const IrSensors sensors(
      wall.scene,
      std::make_shared<Scenery>(wall.scene.arena, &wall.scene.calibration.ir_ray, "test"));
  for (double d : {0.004, 0.01, 0.02, 0.045})
    for (double alpha : {0.0, 0.35, -0.6}) {
      std::array<double, kIrSensorCount> mean{};
      sensors.mean_readings(wall.pose(d, alpha), mean);
      const double expected = wall.analytic(d, alpha, 1.0);
      EXPECT_NEAR(mean[kSensor], expected, 1e-9 * expected) << "d " << d << " alpha " << alpha;
      EXPECT_GT(mean[kSensor], wall.scene.calibration.ir_ray.sensors[kSensor].offset_counts + 1.0);
    }
  // What one ray sees: its distance and incidence angle from the hit triangle's normal.
  RayHit hits[7];
  sensors.cast_rays(wall.pose(0.02, 0.35), kSensor, hits);
  const RayFan fan = make_ray_fan(wall.scene.calibration.ir_ray.sensors[kSensor], 7);
  for (int j = 0; j < 7; ++j) {
    const double beta = 0.35 + fan.angle_rad[j];
    ASSERT_TRUE(hits[j].hit) << j;
    EXPECT_NEAR(hits[j].distance_m, 0.02 / std::cos(beta), 1e-12) << j;
    EXPECT_NEAR(hits[j].cos_incidence, std::cos(beta), 1e-12) << j;
  }
}

TEST(IrRaySensors, TheSimulatorsReadingIsTheRoundedMean) {
  FlatWall wall(1.0, 7);
  const KinematicSimulator sim(wall.scene);
  const RigidTransform X = wall.pose(0.015, 0.2);
  const Pose2 pose{X.origin_m[0], X.origin_m[1], std::atan2(X.rotation[1][0], X.rotation[0][0])};
  Rng rng(1, 0);
  ProximityReadings p{};
  sim.read_sensors(pose, rng, p);
  EXPECT_EQ(p[kSensor], static_cast<int>(std::lround(wall.analytic(0.015, 0.2, 1.0))));
}

TEST(IrRaySensors, ReflectanceScalesTheReading) {
  std::array<double, 3> signal{};
  const double rho[3] = {1.0, 0.5, 0.2};
  for (int k = 0; k < 3; ++k) {
    const FlatWall wall(rho[k], 5);
    const IrSensors sensors(
        wall.scene,
        std::make_shared<Scenery>(wall.scene.arena, &wall.scene.calibration.ir_ray, "test"));
    std::array<double, kIrSensorCount> mean{};
    sensors.mean_readings(wall.pose(0.012, 0.25), mean);
    signal[k] = mean[kSensor] - wall.scene.calibration.ir_ray.sensors[kSensor].offset_counts;
  }
  ASSERT_GT(signal[0], 100.0);
  EXPECT_NEAR(signal[1], 0.5 * signal[0], 1e-9 * signal[0]);
  EXPECT_NEAR(signal[2], 0.2 * signal[0], 1e-9 * signal[0]);
}

TEST(IrRaySensors, ObstaclesBlockRays) {
  Scene scene = test::scene_with_ray_model("raycast");
  scene.fidelity.reading_noise = false;
  scene.calibration.ir_ray.reflectance["test_board"] = 1.0;
  const IrMount& m = scene.robot.ir[kSensor];
  // IR7 faces the wall (+x) from 30 mm.
  const double theta = -m.heading_rad;
  const double c = std::cos(theta), s = std::sin(theta);
  const double sensor_x = scene.arena.radius_m - 0.03;
  const RigidTransform X =
      RigidTransform::planar({sensor_x - (c * m.x_m - s * m.y_m), -(s * m.x_m + c * m.y_m), theta});
  const auto reading = [&](const Arena& arena) {
    const IrSensors sensors(scene,
                            std::make_shared<Scenery>(arena, &scene.calibration.ir_ray, "test"));
    std::array<double, kIrSensorCount> mean{};
    sensors.mean_readings(X, mean);
    return mean[kSensor];
  };
  const double wall_only = reading(scene.arena);
  Arena boxed = scene.arena;  // a board 12 mm in front of the sensor
  boxed.obstacles.push_back(
      test::box_obstacle("board", "test_board", {0.004, 0.1, 0.05}, sensor_x + 0.014, 0.0, 0.0));
  Arena post = scene.arena;  // a post 10 mm in front
  post.obstacles.push_back(
      test::cylinder_obstacle("post", "test_board", 0.01, 0.05, sensor_x + 0.02, 0.0));
  Arena low = scene.arena;  // a board below the sensors' height: rays pass over it
  low.obstacles.push_back(
      test::box_obstacle("low", "test_board", {0.004, 0.1, 0.02}, sensor_x + 0.014, 0.0, 0.0));
  Arena behind = scene.arena;  // a board behind the robot
  behind.obstacles.push_back(
      test::box_obstacle("behind", "test_board", {0.004, 0.1, 0.05}, sensor_x - 0.1, 0.0, 0.0));
  EXPECT_GT(wall_only, scene.calibration.ir_ray.sensors[kSensor].offset_counts + 50.0);
  EXPECT_GT(reading(boxed), wall_only + 100.0);
  EXPECT_GT(reading(post), wall_only + 50.0);
  EXPECT_DOUBLE_EQ(reading(low), wall_only);
  EXPECT_DOUBLE_EQ(reading(behind), wall_only);
}

TEST(IrRaySensors, SkippingWhatCannotBeSeenChangesNoReading) {
  Scene scene = test::scene_with_ray_model("raycast");
  scene.fidelity.reading_noise = false;
  scene.calibration.ir_ray.reflectance["test_board"] = 0.8;
  scene.arena.obstacles.push_back(
      test::box_obstacle("board", "test_board", {0.05, 0.02, 0.05}, 0.1, 0.05, 0.4));
  scene.arena.obstacles.push_back(
      test::cylinder_obstacle("post", "test_board", 0.02, 0.05, -0.15, -0.1));
  // Skipping sensors with nothing in range, and leaving out wall faces no sensor can face
  // (the walls' backs, tops and bottoms for sensors at their mounting heights).
  const auto culled = std::make_shared<Scenery>(scene.arena, &scene.calibration.ir_ray, "test",
                                                ray_origins(scene.robot, Dynamics::kinematic));
  const auto full = std::make_shared<Scenery>(scene.arena, &scene.calibration.ir_ray, "test",
                                              RayOrigins{0.0, INFINITY, false});
  const IrSensors skipping(scene, culled, true), casting(scene, full, false);
  Rng rng(7, 0);
  int seen = 0;
  for (int k = 0; k < 400; ++k) {
    const double r = 0.36 * std::sqrt(rng.uniform01()), a = 2 * M_PI * rng.uniform01();
    const Pose2 pose{r * std::cos(a), r * std::sin(a), 2 * M_PI * rng.uniform01()};
    std::array<double, kIrSensorCount> a1{}, a2{};
    skipping.mean_readings(RigidTransform::planar(pose), a1);
    casting.mean_readings(RigidTransform::planar(pose), a2);
    for (int i = 0; i < kIrSensorCount; ++i) {
      EXPECT_EQ(a1[i], a2[i]) << "pose " << k << " sensor " << i;
      seen += a2[i] > scene.calibration.ir_ray.sensors[i].offset_counts + 1.0;
    }
  }
  EXPECT_GT(seen, 100);  // many readings did see something
}

/// Lookup tables that sample the ray model's face-on response of each sensor (one ray, no angle
/// term), every 0.25 mm to its range.
IrLookupModel tables_of(const IrRayModel& model) {
  IrLookupModel lookup;
  for (int i = 0; i < kIrSensorCount; ++i) {
    const IrRayParameters& p = model.sensors[i];
    const RayFan fan = make_ray_fan(p, 1);
    std::vector<double> d, r, noise;
    for (int k = 0; k <= 480; ++k) {
      const RayHit hit{true, model.max_range_m * k / 480.0, 1.0, 1.0};
      d.push_back(hit.distance_m);
      r.push_back(std::min(double(kIrMaxReading), mean_ray_reading(p, fan, &hit)));
      noise.push_back(0.0);
    }
    lookup.sensors[i] = IrLookupTable(d, r, noise, "test");
  }
  return lookup;
}

TEST(IrRaySensors, OneRayWithoutAngleTermReproducesTheLookupModel) {
  Scene ray = test::scene_with_ray_model("raycast");
  ray.fidelity.rays_per_sensor = 1;
  ray.fidelity.reading_noise = false;
  ray.calibration.ir_ray = test::stand_in_ray_model();
  ray.calibration.ir_ray.reflectance["grey_panel"] = 1.0;  // the lookup model knows no surfaces
  for (auto& p : ray.calibration.ir_ray.sensors) p.angle_exponent = 0.0;
  Scene lookup = ray;
  lookup.fidelity = fidelity_preset("minimal");
  lookup.fidelity.reading_noise = false;
  lookup.calibration.ir_lookup = tables_of(ray.calibration.ir_ray);
  const KinematicSimulator ray_sim(ray), lookup_sim(lookup);
  Rng rng(3, 0), unused(0, 0);
  int close = 0;
  for (int k = 0; k < 300; ++k) {
    const double r = 0.25 + 0.11 * rng.uniform01(), a = 2 * M_PI * rng.uniform01();
    const Pose2 pose{r * std::cos(a), r * std::sin(a), 2 * M_PI * rng.uniform01() - M_PI};
    ProximityReadings by_ray{}, by_lookup{};
    ray_sim.read_sensors(pose, unused, by_ray);
    lookup_sim.read_sensors(pose, unused, by_lookup);
    for (int i = 0; i < kIrSensorCount; ++i) {
      // The same distance, up to the wall mesh's 1-degree facets (within 15 micrometres of the
      // circle): allow one count of rounding plus the table's slope over 20 micrometres.
      const IrMount& m = ray.robot.ir[i];
      const double c = std::cos(pose.theta_rad), s = std::sin(pose.theta_rad);
      const double h = pose.theta_rad + m.heading_rad;
      const double d = test::ray_circle_distance(pose.x_m + c * m.x_m - s * m.y_m,
                                                 pose.y_m + s * m.x_m + c * m.y_m, std::cos(h),
                                                 std::sin(h), ray.arena.radius_m);
      const IrLookupTable& t = lookup.calibration.ir_lookup.sensors[i];
      const double slope =
          std::abs(t.reading_at(d + 1e-4) - t.reading_at(std::max(0.0, d - 1e-4))) / 2e-4;
      EXPECT_LE(std::abs(by_ray[i] - by_lookup[i]), 1.0 + slope * 2e-5)
          << "pose " << k << " sensor " << i << " at " << d << " m";
      close += d < 0.03;
    }
  }
  EXPECT_GT(close, 50);  // the comparison covered readings near the wall
}

TEST(IrRaySensors, RaycastRefreshesAt64HzAndHoldsBetween) {
  Scene scene = test::scene_with_ray_model("raycast");
  const KinematicSimulator sim(scene);
  std::vector<TraceRow> trace;
  sim.rollout({0.3, 0.0, 0.0}, 100, 3, 0, &trace);  // near the wall: readings vary with noise
  int changes = 0;
  for (std::size_t k = 1; k < trace.size(); ++k) changes += trace[k].ir != trace[k - 1].ir;
  EXPECT_EQ(changes, 63);
}

TEST(IrRaySensors, ASurfaceWithoutReflectanceIsRefused) {
  Scene scene = test::scene_with_ray_model("raycast");
  scene.calibration.source = "cal.yaml";
  scene.arena.obstacles.push_back(
      test::box_obstacle("crate", "mystery_paint", {0.05, 0.05, 0.05}, 0.1, 0.1, 0.0));
  const std::string m = error_of([&] { make_simulator(scene); });
  EXPECT_NE(m.find("cal.yaml: surface 'mystery_paint' of obstacle 'crate'"), std::string::npos)
      << m;
  EXPECT_EQ(m.find('\n'), std::string::npos);
  scene.fidelity = fidelity_preset("dynamic");
  EXPECT_NE(error_of([&] { make_simulator(scene); }).find("mystery_paint"), std::string::npos);
}

TEST(IrRaySensors, ARayFidelityNeedsARayCalibration) {
  for (const char* preset : {"raycast", "dynamic"}) {
    Scene scene = test::scene_with_ray_model(preset);
    scene.calibration.has_ir_ray = false;
    scene.calibration.source = "old.yaml";
    const std::string m = error_of([&] { make_simulator(scene); });
    EXPECT_NE(m.find("old.yaml: fidelity " + std::string(preset) +
                     " uses the ray IR model, but this calibration has no ir_ray section"),
              std::string::npos)
        << m;
  }
}

}  // namespace
}  // namespace foresight
