// Fidelity as a value: presets, every axis settable alone from YAML, validation.
#include "foresight/model/fidelity.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <iterator>
#include <sstream>
#include <utility>
#include <vector>

#include "support/test_support.hpp"

namespace foresight {
namespace {

using test::error_of;

TEST(FidelityPresets, BundleTheAxes) {
  const Fidelity m = fidelity_preset("minimal"), r = fidelity_preset("raycast"),
                 d = fidelity_preset("dynamic");
  EXPECT_EQ(m.dynamics, Dynamics::kinematic);
  EXPECT_EQ(m.sensor, SensorModel::lookup);
  EXPECT_EQ(m.sensor_refresh_hz, 0.0);
  EXPECT_EQ(r.dynamics, Dynamics::kinematic);
  EXPECT_EQ(r.sensor, SensorModel::ray);
  EXPECT_EQ(r.rays_per_sensor, 7);
  EXPECT_EQ(r.sensor_refresh_hz, 64.0);
  EXPECT_EQ(d.dynamics, Dynamics::rigid_body);
  EXPECT_EQ(d.sensor, SensorModel::ray);
  EXPECT_EQ(d.substeps, 2);
  EXPECT_EQ(d.solver_iterations, 10);
  EXPECT_EQ(steps_per_control_period(d), 1);
  for (const Fidelity& f : {m, r, d}) {
    EXPECT_NO_THROW(validate(f, f.name));
    EXPECT_TRUE(f.reading_noise && f.wheel_noise) << f.name;
  }
  EXPECT_NE(error_of([] { fidelity_preset("maximal"); }).find("unknown fidelity 'maximal'"),
            std::string::npos);
}

TEST(FidelityFiles, SetEveryAxisAlone) {
  test::ScratchDir dir;
  struct Case {
    const char* line;
    std::function<bool(const Fidelity&)> holds;
  };
  const Case cases[] = {
      {"dynamics: rigid_body",
       [](const Fidelity& f) { return f.dynamics == Dynamics::rigid_body; }},
      {"sensor: ray", [](const Fidelity& f) { return f.sensor == SensorModel::ray; }},
      {"rays_per_sensor: 13", [](const Fidelity& f) { return f.rays_per_sensor == 13; }},
      {"dt_s: 0.0025",
       [](const Fidelity& f) { return f.dt_s == 0.0025 && steps_per_control_period(f) == 4; }},
      {"substeps: 8", [](const Fidelity& f) { return f.substeps == 8; }},
      {"solver_iterations: 4", [](const Fidelity& f) { return f.solver_iterations == 4; }},
      {"sensor_refresh_hz: 50", [](const Fidelity& f) { return f.sensor_refresh_hz == 50.0; }},
      {"reading_noise: false", [](const Fidelity& f) { return !f.reading_noise; }},
      {"wheel_noise: false", [](const Fidelity& f) { return !f.wheel_noise; }},
  };
  const Fidelity base = fidelity_preset("minimal");
  for (const Case& c : cases) {
    const std::string path = dir.write("f.yaml", std::string(c.line) + "\n");
    const Fidelity f = load_fidelity(path);
    EXPECT_TRUE(c.holds(f)) << c.line;
    EXPECT_EQ(f.name, path);
    // Everything else stays the preset's.
    int same = (f.dynamics == base.dynamics) + (f.sensor == base.sensor) +
               (f.rays_per_sensor == base.rays_per_sensor) + (f.dt_s == base.dt_s) +
               (f.substeps == base.substeps) + (f.solver_iterations == base.solver_iterations) +
               (f.sensor_refresh_hz == base.sensor_refresh_hz) +
               (f.reading_noise == base.reading_noise) + (f.wheel_noise == base.wheel_noise);
    EXPECT_EQ(same, 8) << c.line;
  }
  const Fidelity f = load_fidelity(dir.write("g.yaml", "preset: dynamic\nsensor: lookup\n"));
  EXPECT_EQ(f.dynamics, Dynamics::rigid_body);
  EXPECT_EQ(f.sensor, SensorModel::lookup);
  EXPECT_EQ(f.substeps, 2);
}

TEST(FidelityFiles, NameTheFileAndLineOfABadSetting) {
  test::ScratchDir dir;
  const auto check = [&](const std::string& text, const std::string& fragment) {
    const std::string m = error_of([&] { load_fidelity(dir.write("bad.yaml", text)); });
    EXPECT_NE(m.find(fragment), std::string::npos) << text << " -> " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  };
  check("preset: raycast\nray_count: 3\n", "bad.yaml:2: unknown key 'ray_count'");
  check("substeps: two\n", "bad.yaml:1: substeps must be");
  check("solver_iterations: 0\n", "bad.yaml:1: solver_iterations = 0 is outside");
  check("solver_iterations: 101\n", "bad.yaml:1: solver_iterations = 101 is outside");
  check("rays_per_sensor: 2.5\n", "bad.yaml:1: rays_per_sensor must be an integer");
  check("rays_per_sensor: 65\n", "bad.yaml:1: rays_per_sensor = 65 is outside");
  check("dt_s: 0.02\n", "bad.yaml:1: dt_s = 0.02 is outside");
  check("dt_s: 0.003\n", "bad.yaml: dt_s must divide the 10 ms control period");
  check("sensor_refresh_hz: 0.5\n", "bad.yaml: sensor_refresh_hz must be 0");
  check("sensor: sonar\n", "bad.yaml:1: sensor must be one of");
  check("preset: fancy\n", "bad.yaml:1: preset must be one of");
  check("reading_noise: sometimes\n", "bad.yaml:1: reading_noise must be true or false");
  check("- a list\n", "bad.yaml:1: fidelity settings must be a mapping");
  EXPECT_NE(error_of([&] { load_fidelity(dir.file("absent.yaml")); }).find("absent.yaml"),
            std::string::npos);
}

// Every row of the table is read from a fidelity file under its key, at both ends of its range,
// and refused just outside it with the file, the line and the range in one line.
TEST(FidelityFields, EveryFieldIsReadFromAFileAndRefusedOutOfRange) {
  test::ScratchDir dir;
  std::ostringstream fmt;
  const auto text = [&fmt](double v) {
    fmt.str("");
    fmt << v;
    return fmt.str();
  };
  for (const FidelityField& a : kFidelityFields) {
    SCOPED_TRACE(a.key);
    EXPECT_EQ(find_fidelity_field(a.key), &a);
    const auto load = [&](const std::string& value) {
      return load_fidelity(dir.write("f.yaml", std::string(a.key) + ": " + value + "\n"));
    };
    const auto refused = [&](const std::string& value, const std::string& range_end) {
      const std::string m = error_of([&] { load(value); });
      EXPECT_NE(m.find("f.yaml"), std::string::npos) << m;
      EXPECT_NE(m.find(a.key), std::string::npos) << m;
      EXPECT_NE(m.find(range_end), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    };
    switch (a.type) {
      case FidelityFieldType::choice:
        for (int i : {0, 1}) EXPECT_EQ(a.choice_of(load(a.choices[i])), i);
        refused("neither", std::string(a.choices[0]) + ", " + a.choices[1]);
        break;
      case FidelityFieldType::flag:
        EXPECT_FALSE(load("false").*a.flag);
        EXPECT_TRUE(load("true").*a.flag);
        refused("2", "true or false");
        break;
      case FidelityFieldType::integer:
        EXPECT_EQ(load(text(a.lo)).*a.integer, a.lo);
        EXPECT_EQ(load(text(a.hi)).*a.integer, a.hi);
        refused(text(a.lo - 1), "[" + text(a.lo));
        refused(text(a.hi + 1), text(a.hi) + "]");
        break;
      case FidelityFieldType::number:
        EXPECT_EQ(load(text(a.lo)).*a.number, a.lo);
        EXPECT_EQ(load(text(a.hi)).*a.number, a.hi);
        if (a.zero_means) EXPECT_EQ(load("0").*a.number, 0.0);
        refused(text(a.lo / 2), "[" + text(a.lo));
        refused(text(a.hi * 2), text(a.hi) + "]");
        break;
    }
  }
}

// validate() refuses each numeric field out of its range, naming the field and the range.
TEST(FidelityFields, ValidateChecksEveryRange) {
  for (const FidelityField& a : kFidelityFields) {
    if (a.type != FidelityFieldType::integer && a.type != FidelityFieldType::number) continue;
    SCOPED_TRACE(a.key);
    for (const double bad : {a.lo - 1.0, a.hi + 1.0}) {
      Fidelity f = fidelity_preset("minimal");
      if (a.type == FidelityFieldType::integer)
        f.*a.integer = static_cast<int>(bad);
      else
        f.*a.number = bad == 0.0 ? a.lo / 2 : bad;
      const std::string m = error_of([&] { validate(f, "here"); });
      EXPECT_EQ(m, "here: " + std::string(a.key) + " must be " + accepted_values(a));
    }
  }
}

// visit_axes visits the name, the preset and every row, in the table's order, each from its own
// member: changing one axis changes only the value visited under its key.
TEST(FidelityFields, VisitAxesCoversEveryField) {
  const auto visited = [](const Fidelity& f) {
    std::vector<std::pair<std::string, std::string>> kv;
    visit_axes(f, [&kv](const char* key, const auto& v) {
      std::ostringstream s;
      s << v;
      kv.emplace_back(key, s.str());
    });
    return kv;
  };
  const Fidelity base = fidelity_preset("raycast");
  const auto before = visited(base);
  ASSERT_EQ(before.size(), 2 + std::size(kFidelityFields));
  EXPECT_EQ(before[0].first, "name");
  EXPECT_EQ(before[1].first, "preset");
  for (std::size_t i = 0; i < std::size(kFidelityFields); ++i) {
    const FidelityField& a = kFidelityFields[i];
    SCOPED_TRACE(a.key);
    EXPECT_EQ(before[2 + i].first, a.key);
    Fidelity f = base;
    switch (a.type) {
      case FidelityFieldType::choice:
        a.set_choice(f, 1 - a.choice_of(f));
        break;
      case FidelityFieldType::integer:
        f.*a.integer = f.*a.integer == a.lo ? int(a.hi) : int(a.lo);
        break;
      case FidelityFieldType::number:
        f.*a.number = f.*a.number == a.lo ? a.hi : a.lo;
        break;
      case FidelityFieldType::flag:
        f.*a.flag = !(f.*a.flag);
        break;
    }
    const auto after = visited(f);
    for (std::size_t j = 0; j < after.size(); ++j)
      EXPECT_EQ(after[j].second != before[j].second, j == 2 + i) << after[j].first;
  }
}

}  // namespace
}  // namespace foresight
