#include "foresight/model/fidelity.hpp"

#include <cmath>
#include <filesystem>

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

void validate(const Fidelity& f, const std::string& origin) {
  const auto fail = [&](const std::string& what) { throw InputError(origin + ": " + what); };
  if (!(f.dt_s >= 1e-4 && f.dt_s <= kControlPeriodS)) fail("dt_s must be in [0.0001, 0.01]");
  const int n = steps_per_control_period(f);
  if (std::abs(n * f.dt_s - kControlPeriodS) > 1e-9)
    fail("dt_s must divide the 10 ms control period into a whole number of steps");
  if (f.substeps < 1 || f.substeps > 100) fail("substeps must be in [1, 100]");
  if (f.solver_iterations < 1 || f.solver_iterations > 100)
    fail("solver_iterations must be in [1, 100]");
  if (f.rays_per_sensor < 1 || f.rays_per_sensor > 64) fail("rays_per_sensor must be in [1, 64]");
  if (!(f.sensor_refresh_hz == 0.0 ||
        (f.sensor_refresh_hz >= 1.0 && f.sensor_refresh_hz <= 1000.0)))
    fail("sensor_refresh_hz must be 0 (every control step) or in [1, 1000]");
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
  f.dynamics =
      map.choice("dynamics", {"kinematic", "rigid_body"}, to_string(f.dynamics)) == "kinematic"
          ? Dynamics::kinematic
          : Dynamics::rigid_body;
  f.sensor = map.choice("sensor", {"lookup", "ray"}, to_string(f.sensor)) == "lookup"
                 ? SensorModel::lookup
                 : SensorModel::ray;
  f.rays_per_sensor = static_cast<int>(map.integer("rays_per_sensor", 1, 64, f.rays_per_sensor));
  f.dt_s = map.number("dt_s", 1e-4, kControlPeriodS, f.dt_s);
  f.substeps = static_cast<int>(map.integer("substeps", 1, 100, f.substeps));
  f.solver_iterations =
      static_cast<int>(map.integer("solver_iterations", 1, 100, f.solver_iterations));
  f.sensor_refresh_hz = map.number("sensor_refresh_hz", 0.0, 1000.0, f.sensor_refresh_hz);
  f.reading_noise = map.boolean("reading_noise", f.reading_noise);
  f.wheel_noise = map.boolean("wheel_noise", f.wheel_noise);
  map.finish();
  validate(f, name_or_file);
  return f;
}

std::string to_string(Dynamics d) { return d == Dynamics::kinematic ? "kinematic" : "rigid_body"; }
std::string to_string(SensorModel s) { return s == SensorModel::lookup ? "lookup" : "ray"; }

}  // namespace foresight
