#include "foresight/model/calibration.hpp"

#include <gtest/gtest.h>

#include <regex>

#include "foresight/core/error.hpp"
#include "foresight/io/shipped_files.hpp"
#include "foresight/model/fidelity.hpp"
#include "foresight/model/scene.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

std::string shipped() { return shipped_path("calibration/epuck.yaml"); }

using test::error_of;

TEST(Calibration, RoundTripsThroughYaml) {
  const Calibration a = load_calibration(shipped());
  test::ScratchDir dir;
  const Calibration b = load_calibration(dir.write("c.yaml", format_calibration_yaml(a)));
  EXPECT_EQ(a.produced_by, b.produced_by);
  EXPECT_EQ(a.motor.wheel_speed_noise_steps_s, b.motor.wheel_speed_noise_steps_s);
  for (int i = 0; i < kIrSensorCount; ++i) {
    EXPECT_EQ(a.ir_lookup.sensors[i].reading(), b.ir_lookup.sensors[i].reading());
    EXPECT_EQ(a.ir_lookup.sensors[i].noise_amplitude(), b.ir_lookup.sensors[i].noise_amplitude());
  }
}

TEST(Calibration, RefusesUnknownKeysWrongTypesAndRangesWithTheLine) {
  test::ScratchDir dir;
  const std::string text = test::read_file(shipped());
  const auto edited = [&](const std::string& from, const std::string& to) {
    return dir.write("c.yaml", std::regex_replace(text, std::regex(from), to));
  };
  std::string m = error_of([&] {
    load_calibration(edited("  max_speed_steps_s:", "  max_sped_steps_s: 3\n  max_speed_steps_s:"));
  });
  EXPECT_NE(m.find("c.yaml:4: unknown key 'max_sped_steps_s'"), std::string::npos) << m;
  m = error_of([&] {
    load_calibration(edited("steps_per_revolution: 1000", "steps_per_revolution: many"));
  });
  EXPECT_NE(m.find("c.yaml:3: steps_per_revolution must be a finite number"), std::string::npos)
      << m;
  m = error_of(
      [&] { load_calibration(edited("steps_per_revolution: 1000", "steps_per_revolution: -5")); });
  EXPECT_NE(m.find("c.yaml:3: steps_per_revolution = -5 is outside"), std::string::npos) << m;
  m = error_of([&] { load_calibration(edited("reading: \\[4095", "reading: [9999")); });
  EXPECT_NE(m.find("c.yaml:"), std::string::npos) << m;
  m = error_of([&] { load_calibration(dir.write("bad.yaml", "motor: [1, 2\n")); });
  EXPECT_NE(m.find("bad.yaml:"), std::string::npos) << m;
  EXPECT_NE(m.find("malformed YAML"), std::string::npos) << m;
  m = error_of([&] { load_calibration(dir.file("absent.yaml")); });
  EXPECT_NE(m.find("absent.yaml: file not found"), std::string::npos) << m;
}

TEST(Fidelity, PresetsAndFiles) {
  EXPECT_EQ(fidelity_preset("minimal").dynamics, Dynamics::kinematic);
  EXPECT_EQ(fidelity_preset("minimal").sensor, SensorModel::lookup);
  EXPECT_EQ(fidelity_preset("raycast").sensor, SensorModel::ray);
  EXPECT_EQ(fidelity_preset("dynamic").dynamics, Dynamics::rigid_body);
  EXPECT_THROW(fidelity_preset("maximal"), InputError);
  test::ScratchDir dir;
  const Fidelity f =
      load_fidelity(dir.write("f.yaml", "preset: minimal\nsensor_refresh_hz: 64\ndt_s: 0.005\n"));
  EXPECT_EQ(f.sensor_refresh_hz, 64.0);
  EXPECT_EQ(steps_per_control_period(f), 2);
  std::string m =
      error_of([&] { load_fidelity(dir.write("g.yaml", "preset: minimal\nrays: 3\n")); });
  EXPECT_NE(m.find("g.yaml:2: unknown key 'rays'"), std::string::npos) << m;
  m = error_of([&] { load_fidelity(dir.write("h.yaml", "dt_s: 0.003\n")); });
  EXPECT_NE(m.find("h.yaml: dt_s must divide"), std::string::npos) << m;
  m = error_of([&] { load_fidelity(dir.write("i.yaml", "wheel_noise: maybe\n")); });
  EXPECT_NE(m.find("i.yaml:1: wheel_noise must be true or false"), std::string::npos) << m;
}

}  // namespace
}  // namespace foresight
