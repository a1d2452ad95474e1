#include "suite/bench_levels.hpp"

#include <sstream>

#include "foresight/core/error.hpp"

namespace foresight {
namespace {

BenchLevel preset(const std::string& name) {
  Fidelity f = fidelity_preset(name);
  return {name, "preset", f};
}

/// `base` with one axis changed by `change`, named "BASE AXIS=VALUE".
template <typename Change>
BenchLevel along(const std::string& base, const std::string& axis, const std::string& value,
                 Change change) {
  BenchLevel level = preset(base);
  change(level.fidelity);
  level.name = base + " " + axis + "=" + value;
  level.axis = axis;
  level.fidelity.name = level.name;
  validate(level.fidelity, "bench level " + level.name);
  return level;
}

}  // namespace

std::vector<BenchLevel> bench_levels() {
  std::vector<BenchLevel> levels{preset("minimal"), preset("raycast"), preset("dynamic")};
  for (int rays : {1, 3, 5})
    levels.push_back(along("raycast", "rays_per_sensor", std::to_string(rays),
                           [rays](Fidelity& f) { f.rays_per_sensor = rays; }));
  levels.push_back(
      along("dynamic", "rays_per_sensor", "1", [](Fidelity& f) { f.rays_per_sensor = 1; }));
  const std::pair<double, const char*> steps[] = {
      {0.005, "0.005"}, {0.002, "0.002"}, {0.001, "0.001"}};
  for (const auto& [dt, text] : steps)
    levels.push_back(along("minimal", "dt_s", text, [dt = dt](Fidelity& f) { f.dt_s = dt; }));
  levels.push_back(
      along("minimal", "sensor_refresh_hz", "64", [](Fidelity& f) { f.sensor_refresh_hz = 64.0; }));
  levels.push_back(
      along("raycast", "sensor_refresh_hz", "0", [](Fidelity& f) { f.sensor_refresh_hz = 0.0; }));
  for (int substeps : {1, 2, 8})
    levels.push_back(along("dynamic", "substeps", std::to_string(substeps),
                           [substeps](Fidelity& f) { f.substeps = substeps; }));
  // The constraint solver's iterations, the largest part of a rigid-body step after contacts.
  levels.push_back(
      along("dynamic", "solver_iterations", "3", [](Fidelity& f) { f.solver_iterations = 3; }));
  // Dynamics on under the minimal model's sensors, with the dynamic preset's sub-steps (off under
  // the dynamic preset's sensors is raycast itself).
  levels.push_back(along("minimal", "dynamics", "rigid_body", [](Fidelity& f) {
    f.dynamics = Dynamics::rigid_body;
    f.substeps = fidelity_preset("dynamic").substeps;
  }));
  return levels;
}

std::vector<BenchLevel> select_bench_levels(const std::string& names) {
  const std::vector<BenchLevel> all = bench_levels();
  if (names == "all") return all;
  std::vector<BenchLevel> chosen;
  std::istringstream in(names);
  std::string name;
  while (std::getline(in, name, ',')) {
    bool found = false;
    for (const BenchLevel& level : all)
      if (level.name == name) {
        chosen.push_back(level);
        found = true;
      }
    if (!found) {
      std::string known;
      for (const BenchLevel& level : all) known += (known.empty() ? "" : ", ") + level.name;
      throw FieldError("levels", "unknown level '" + name + "' (known: all, " + known + ")");
    }
  }
  if (chosen.empty()) throw FieldError("levels", "names no level");
  return chosen;
}

}  // namespace foresight
