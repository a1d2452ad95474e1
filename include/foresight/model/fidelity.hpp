#pragma once
/// \file Fidelity: how faithfully a rollout simulates the robot. A value, not a class hierarchy:
/// every axis can be set on its own, and named presets bundle them.
#include <string>

#include "foresight/export.hpp"

namespace foresight {

/// How the robot moves.
enum class Dynamics {
  kinematic,   ///< 2D differential-drive kinematics, the wall as a hard boundary
  rigid_body,  ///< Bullet rigid bodies: wheels on a floor, contacts with walls
};

/// How IR readings are produced.
enum class SensorModel {
  lookup,  ///< one ray per sensor, distance-only face-on lookup table
  ray,     ///< a cone of rays with incidence-angle and reflectance terms
};

/// Every axis of fidelity. Defaults are the `minimal` preset (the paper's model). Each axis can
/// be set on its own; an axis a model has no use for is ignored by it (rays_per_sensor by the
/// lookup model, which casts one ray on each sensor's axis; substeps and solver_iterations by
/// kinematic dynamics).
struct Fidelity {
  std::string name = "minimal";    ///< preset name, or the file it was loaded from
  std::string preset = "minimal";  ///< the preset it is, or that its file starts from
  Dynamics dynamics = Dynamics::kinematic;
  SensorModel sensor = SensorModel::lookup;
  int rays_per_sensor = 1;  ///< rays in each sensor's cone (ray model), 1..64
  double dt_s = 0.01;       ///< simulation step; the 10 ms control period is a multiple
  int substeps = 1;         ///< physics sub-steps per simulation step (rigid body), 1..100
  /// Bullet's constraint-solver iterations per physics step once the solver is warm (rigid body),
  /// 1..100: fewer are cheaper and further from the converged contacts (bench/results/README.md).
  int solver_iterations = 10;
  double sensor_refresh_hz = 0.0;  ///< 0: fresh readings every control step; else held between
  bool reading_noise = true;       ///< noise on IR readings (the sensor model's own law)
  bool wheel_noise = true;         ///< uniform noise on wheel speeds
};

/// The named presets (see ../shared/design.md):
/// - `minimal`: kinematic, lookup sensors, dt 10 ms, readings every control step;
/// - `raycast`: kinematic, ray sensors with 7 rays, readings refreshed at 64 Hz;
/// - `dynamic`: rigid-body, ray sensors with 7 rays at 64 Hz, dt 10 ms in 2 sub-steps of 5 ms,
///   10 solver iterations a sub-step.
/// All with reading and wheel noise. Throws InputError for an unknown name.
FORESIGHT_API Fidelity fidelity_preset(const std::string& name);

/// A preset name, or a YAML file of settings: optional `preset: NAME` (default minimal), then
/// any of the keys dynamics (kinematic|rigid_body), sensor (lookup|ray), rays_per_sensor, dt_s,
/// substeps, solver_iterations, sensor_refresh_hz, reading_noise, wheel_noise to override it.
/// Throws InputError naming the file and line for an unknown key, a wrong type or an
/// out-of-range value, and naming the file for settings that do not fit together (validate).
FORESIGHT_API Fidelity load_fidelity(const std::string& name_or_file);

/// Throws InputError (prefixed with `origin`) unless every axis is in range and the 10 ms
/// control period is a whole number of steps.
FORESIGHT_API void validate(const Fidelity& fidelity, const std::string& origin);

/// validate(), and throws InputError unless the fidelity's dynamics is `dynamics` (what the
/// simulator checking it simulates).
FORESIGHT_API void require_dynamics(const Fidelity& fidelity, Dynamics dynamics);

/// Simulation steps per 10 ms control period.
FORESIGHT_API int steps_per_control_period(const Fidelity& fidelity);

/// Calls visit(key, value) for the name and every axis of `f`, in the order and with the keys of
/// a fidelity file (dynamics and sensor as their names), so that every writer of a fidelity
/// (JSON, YAML, tables) lists the same fields.
template <class Visit>
void visit_axes(const Fidelity& f, Visit&& visit);

/// "kinematic"/"rigid_body" and "lookup"/"ray".
FORESIGHT_API std::string to_string(Dynamics d);
FORESIGHT_API std::string to_string(SensorModel s);

template <class Visit>
void visit_axes(const Fidelity& f, Visit&& visit) {
  visit("name", f.name);
  visit("preset", f.preset);
  visit("dynamics", to_string(f.dynamics));
  visit("sensor", to_string(f.sensor));
  visit("rays_per_sensor", f.rays_per_sensor);
  visit("dt_s", f.dt_s);
  visit("substeps", f.substeps);
  visit("solver_iterations", f.solver_iterations);
  visit("sensor_refresh_hz", f.sensor_refresh_hz);
  visit("reading_noise", f.reading_noise);
  visit("wheel_noise", f.wheel_noise);
}

}  // namespace foresight
