#include "foresight/model/fidelity.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "foresight/control/controller.hpp"
#include "foresight/core/error.hpp"
#include "io/yaml_map.hpp"

namespace foresight {

Fidelity fidelity_preset(const std::string& name) {
  Fidelity f;  // the defaults are `minimal`
  f.name = name;
  f.preset = name;
  if (name == "minimal") return f;
  if (name == "raycast") {
    f.sensor = SensorModel::ray;
    f.rays_per_sensor = 7;
    f.sensor_refresh_hz = 64.0;
    return f;
  }
  if (name == "dynamic") {
    f.dynamics = Dynamics::rigid_body;
    f.sensor = SensorModel::ray;
    f.rays_per_sensor = 7;
    f.sensor_refresh_hz = 64.0;
    f.dt_s = 0.01;
    // 5 ms physics steps: driving straight for 10 s they stay within 0.3 mm of the kinematic
    // model (4 sub-steps: 0.04 mm; 1: 1.2 mm) and 5 s predictions within 0.24 mm of 4
    // sub-steps', at half their cost (see src/sim/bullet/rigid_body_simulator.hpp).
    f.substeps = 2;
    return f;
  }
  throw InputError("unknown fidelity '" + name +
                   "' (presets: minimal, raycast, dynamic; or a .yaml file of settings)");
}

int steps_per_control_period(const Fidelity& fidelity) {
  return static_cast<int>(std::lround(kControlPeriodS / fidelity.dt_s));
}

namespace {
constexpr bool same_key(const char* a, const char* b) {
  while (*a != '\0' && *a == *b) ++a, ++b;
  return *a == *b;
}
/// The row keyed `key` (at compile time: there is one).
constexpr const FidelityField& row(const char* key) {
  for (const FidelityField& a : kFidelityFields)
    if (same_key(a.key, key)) return a;
  throw InputError("no fidelity field " + std::string(key));
}
static_assert(row("dt_s").hi == kControlPeriodS, "a step is at most the control period");
}  // namespace

const FidelityField* find_fidelity_field(const std::string& key) {
  for (const FidelityField& a : kFidelityFields)
    if (key == a.key) return &a;
  return nullptr;
}

std::string accepted_values(const FidelityField& a) {
  std::ostringstream s;
  switch (a.type) {
    case FidelityFieldType::choice:
      s << a.choices[0] << " or " << a.choices[1];
      break;
    case FidelityFieldType::flag:
      s << "true or false";
      break;
    case FidelityFieldType::integer:
    case FidelityFieldType::number:
      if (a.zero_means) s << "0 (" << a.zero_means << ") or ";
      s << "in [" << a.lo << ", " << a.hi << "]";
      break;
  }
  return s.str();
}

bool in_range(const FidelityField& a, double value) {
  return (value >= a.lo && value <= a.hi) || (a.zero_means && value == 0.0);
}

void validate(const Fidelity& f, const std::string& origin) {
  const auto fail = [&](const std::string& what) { throw InputError(origin + ": " + what); };
  for (const FidelityField& a : kFidelityFields) {
    const bool integer = a.type == FidelityFieldType::integer;
    if (!integer && a.type != FidelityFieldType::number) continue;
    if (!in_range(a, integer ? f.*a.integer : f.*a.number))
      fail(std::string(a.key) + " must be " + accepted_values(a));
  }
  const int n = steps_per_control_period(f);
  if (std::abs(n * f.dt_s - kControlPeriodS) > 1e-9)
    fail("dt_s must divide the 10 ms control period into a whole number of steps");
}

void require_dynamics(const Fidelity& f, Dynamics dynamics) {
  if (f.dynamics != dynamics)
    throw InputError("fidelity " + f.name + " has " + to_string(f.dynamics) +
                     " dynamics: not a model of the " + to_string(dynamics) + " simulator");
  validate(f, "fidelity " + f.name);
}

Fidelity load_fidelity(const std::string& name_or_file) {
  const std::filesystem::path p(name_or_file);
  if (p.extension() != ".yaml" && p.extension() != ".yml") {
    Fidelity f = fidelity_preset(name_or_file);
    validate(f, "fidelity " + name_or_file);
    return f;
  }
  io::YamlMap map(io::load_yaml_file(name_or_file), name_or_file, "fidelity settings");
  Fidelity f = fidelity_preset(map.choice("preset", {"minimal", "raycast", "dynamic"}, "minimal"));
  f.name = name_or_file;
  for (const FidelityField& a : kFidelityFields) {
    switch (a.type) {
      case FidelityFieldType::choice: {
        const std::string c =
            map.choice(a.key, {a.choices[0], a.choices[1]}, a.choices[a.choice_of(f)]);
        a.set_choice(f, c == a.choices[0] ? 0 : 1);
        break;
      }
      case FidelityFieldType::integer:
        f.*a.integer = static_cast<int>(
            map.integer(a.key, static_cast<long>(a.lo), static_cast<long>(a.hi), f.*a.integer));
        break;
      case FidelityFieldType::number:  // a 0 that means something is let through to validate()
        f.*a.number =
            map.number(a.key, a.zero_means ? std::min(0.0, a.lo) : a.lo, a.hi, f.*a.number);
        break;
      case FidelityFieldType::flag:
        f.*a.flag = map.boolean(a.key, f.*a.flag);
        break;
    }
  }
  map.finish();
  validate(f, name_or_file);
  return f;
}

std::string to_string(Dynamics d) { return row("dynamics").choices[static_cast<int>(d)]; }
std::string to_string(SensorModel s) { return row("sensor").choices[static_cast<int>(s)]; }

}  // namespace foresight
