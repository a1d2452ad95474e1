#include "foresight/model/calibration.hpp"

#include <gtest/gtest.h>

#include <regex>

#include "foresight/core/error.hpp"
#include "foresight/model/fidelity.hpp"
#include "foresight/model/scene.hpp"
#include "io/shipped_files.hpp"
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

/// The shipped calibration with a spread section of known values, as YAML text.
std::string with_spread() {
  Calibration c = load_calibration(shipped());
  c.spread.present = true;
  c.spread.tracking_position_sd_m = 0.25e-3;
  c.spread.tracking_heading_sd_rad = 2.6e-3;
  c.spread.placed_start_position_sd_m = 2e-3;
  c.spread.placed_start_heading_sd_rad = 0.025;
  c.spread.process["minimal"] = {0.002, 0.15, 0.0, 1.5};
  c.spread.process["raycast"] = {0.003, 0.1, 5.0, 0};
  return format_calibration_yaml(c);
}

TEST(Calibration, SpreadRoundTripsAndFallsBackToNoNoise) {
  test::ScratchDir dir;
  const Calibration c = load_calibration(dir.write("c.yaml", with_spread()));
  ASSERT_TRUE(c.spread.present);
  EXPECT_EQ(c.spread.placed_start_heading_sd_rad, 0.025);
  const ProcessNoise r = c.spread.process_for("raycast");
  EXPECT_EQ(r.wheel_gain_sd, 0.003);
  EXPECT_EQ(r.wheel_gain_time_s, 5.0);
  EXPECT_EQ(c.spread.process_for("minimal").tail_dof, 1.5);
  // A preset the file does not name draws no process noise.
  EXPECT_EQ(c.spread.process_for("dynamic").wheel_gain_sd, 0.0);
}

TEST(Calibration, SpreadRefusesAMissingKeyOrANonFiniteValueWithTheLine) {
  test::ScratchDir dir;
  const std::string text = with_spread();
  const auto edited = [&](const std::string& from, const std::string& to) {
    const std::string out = std::regex_replace(text, std::regex(from), to);
    EXPECT_NE(out, text) << from;
    return dir.write("c.yaml", out);
  };
  std::string m =
      error_of([&] { load_calibration(edited("  placed_start_position_sd_m: [^\\n]*\\n", "")); });
  EXPECT_NE(m.find("c.yaml:"), std::string::npos) << m;
  EXPECT_NE(m.find("placed_start_position_sd_m"), std::string::npos) << m;
  m = error_of([&] { load_calibration(edited(", tail_dof: 1.5", "")); });
  EXPECT_NE(m.find("c.yaml:"), std::string::npos) << m;
  EXPECT_NE(m.find("tail_dof"), std::string::npos) << m;
  for (const char* bad : {".nan", "31", "-1"}) {
    m = error_of(
        [&] { load_calibration(edited("tail_dof: 1.5", std::string("tail_dof: ") + bad)); });
    EXPECT_NE(m.find("tail_dof"), std::string::npos) << bad << ": " << m;
  }
  for (const char* bad : {".nan", ".inf", "-0.1", "many"}) {
    m = error_of([&] {
      load_calibration(edited("tracking_heading_sd_rad: [^\\n]*",
                              std::string("tracking_heading_sd_rad: ") + bad));
    });
    EXPECT_NE(m.find("c.yaml:"), std::string::npos) << bad << ": " << m;
    EXPECT_NE(m.find("tracking_heading_sd_rad"), std::string::npos) << bad << ": " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
  m = error_of([&] { load_calibration(edited("wheel_gain_sd: 0.002", "wheel_gain_sd: .nan")); });
  EXPECT_NE(m.find("wheel_gain_sd"), std::string::npos) << m;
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
