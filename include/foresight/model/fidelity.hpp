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

/// Every axis of fidelity (their keys, units and ranges: kFidelityFields below). Defaults are the
/// `minimal` preset (the paper's model). Each axis can
/// be set on its own; an axis a model has no use for is ignored by it (rays_per_sensor by the
/// lookup model, which casts one ray on each sensor's axis; substeps and solver_iterations by
/// kinematic dynamics).
struct Fidelity {
  std::string name = "minimal";    ///< preset name, or the file it was loaded from
  std::string preset = "minimal";  ///< the preset it is, or that its file starts from
  Dynamics dynamics = Dynamics::kinematic;
  SensorModel sensor = SensorModel::lookup;
  int rays_per_sensor = 1;  ///< rays in each sensor's cone (ray model)
  double dt_s = 0.01;       ///< simulation step; the 10 ms control period is a multiple
  int substeps = 1;         ///< physics sub-steps per simulation step (rigid body)
  /// Bullet's constraint-solver iterations per physics step once the solver is warm (rigid body):
  /// fewer are cheaper and further from the converged contacts (bench/results/README.md).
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
/// any of the keys of kFidelityFields (below) to override it.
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

/// "kinematic"/"rigid_body" and "lookup"/"ray".
FORESIGHT_API std::string to_string(Dynamics d);
FORESIGHT_API std::string to_string(SensorModel s);

/// The kind of value a fidelity field holds.
enum class FidelityFieldType {
  choice,   ///< one of two names (an enum), `choices`
  integer,  ///< a whole number in [lo, hi]
  number,   ///< a real number in [lo, hi] (or 0, when `zero_means` is set)
  flag,     ///< true or false
};

/// One axis of a fidelity: its key (in a fidelity file, a Python dict, JSON), unit, type, valid
/// range and where it lives in Fidelity. The table kFidelityFields below is the one description
/// that the YAML loader, the Python dict, validate() and visit_axes() are all made from: adding
/// an axis is adding a member to Fidelity and a row to the table.
struct FidelityField {
  const char* key;
  const char* unit;  ///< SI unit of the value, "" for none
  FidelityFieldType type;
  const char* meaning;
  double lo = 0.0;  ///< integer, number: the valid range [lo, hi]
  double hi = 0.0;
  const char* zero_means = nullptr;             ///< number: when set, 0 is valid too and means this
  const char* choices[2] = {nullptr, nullptr};  ///< choice: the names of enum values 0 and 1
  int Fidelity::*integer = nullptr;
  double Fidelity::*number = nullptr;
  bool Fidelity::*flag = nullptr;
  int (*choice_of)(const Fidelity&) = nullptr;   ///< choice: the index of the value (0, 1)
  void (*set_choice)(Fidelity&, int) = nullptr;  ///< choice: sets it from that index
};

namespace fidelity_detail {
inline int dynamics_of(const Fidelity& f) { return static_cast<int>(f.dynamics); }
inline void set_dynamics(Fidelity& f, int i) { f.dynamics = static_cast<Dynamics>(i); }
inline int sensor_of(const Fidelity& f) { return static_cast<int>(f.sensor); }
inline void set_sensor(Fidelity& f, int i) { f.sensor = static_cast<SensorModel>(i); }
constexpr FidelityField choice(const char* key, const char* a, const char* b,
                               int (*of)(const Fidelity&), void (*set)(Fidelity&, int),
                               const char* meaning) {
  FidelityField r{key, "", FidelityFieldType::choice, meaning};
  r.choices[0] = a;
  r.choices[1] = b;
  r.choice_of = of;
  r.set_choice = set;
  return r;
}
constexpr FidelityField integer(const char* key, int lo, int hi, int Fidelity::*member,
                                const char* meaning) {
  FidelityField r{key, "", FidelityFieldType::integer, meaning, double(lo), double(hi)};
  r.integer = member;
  return r;
}
constexpr FidelityField number(const char* key, const char* unit, double lo, double hi,
                               const char* zero_means, double Fidelity::*member,
                               const char* meaning) {
  FidelityField r{key, unit, FidelityFieldType::number, meaning, lo, hi, zero_means};
  r.number = member;
  return r;
}
constexpr FidelityField flag(const char* key, bool Fidelity::*member, const char* meaning) {
  FidelityField r{key, "", FidelityFieldType::flag, meaning};
  r.flag = member;
  return r;
}
}  // namespace fidelity_detail

/// Every axis of a fidelity, in the order of a fidelity file (after its `preset`). The dt_s
/// range is the 10 ms control period's (kControlPeriodS); validate() also requires dt_s to
/// divide it into whole steps.
inline constexpr FidelityField kFidelityFields[] = {
    fidelity_detail::choice("dynamics", "kinematic", "rigid_body", fidelity_detail::dynamics_of,
                            fidelity_detail::set_dynamics, "how the robot moves"),
    fidelity_detail::choice("sensor", "lookup", "ray", fidelity_detail::sensor_of,
                            fidelity_detail::set_sensor, "how IR readings are produced"),
    fidelity_detail::integer("rays_per_sensor", 1, 64, &Fidelity::rays_per_sensor,
                             "rays in each sensor's cone (ray model)"),
    fidelity_detail::number("dt_s", "s", 1e-4, 0.01, nullptr, &Fidelity::dt_s,
                            "simulation step; the 10 ms control period is a multiple"),
    fidelity_detail::integer("substeps", 1, 100, &Fidelity::substeps,
                             "physics sub-steps per simulation step (rigid body)"),
    fidelity_detail::integer("solver_iterations", 1, 100, &Fidelity::solver_iterations,
                             "constraint-solver iterations per physics step (rigid body)"),
    fidelity_detail::number("sensor_refresh_hz", "Hz", 1.0, 1000.0, "every control step",
                            &Fidelity::sensor_refresh_hz,
                            "rate readings are refreshed at, held between"),
    fidelity_detail::flag("reading_noise", &Fidelity::reading_noise,
                          "noise on IR readings (the sensor model's own law)"),
    fidelity_detail::flag("wheel_noise", &Fidelity::wheel_noise, "uniform noise on wheel speeds"),
};

/// The row of kFidelityFields keyed `key`, or nullptr.
FORESIGHT_API const FidelityField* find_fidelity_field(const std::string& key);

/// What `field` accepts, for messages: "in [1, 64]", or "0 (every control step) or in [1, 1000]"
/// for a field that also takes 0; "true or false" and "kinematic or rigid_body" for the others.
FORESIGHT_API std::string accepted_values(const FidelityField& field);

/// Whether `value` is in `field`'s range (integer, number fields).
FORESIGHT_API bool in_range(const FidelityField& field, double value);

/// Calls visit(key, value) for the name, the preset and every axis of `f` (kFidelityFields), in
/// the order and with the keys of a fidelity file (dynamics and sensor as their names), so that
/// every writer of a fidelity (JSON, YAML, tables) lists the same fields.
template <class Visit>
void visit_axes(const Fidelity& f, Visit&& visit) {
  visit("name", f.name);
  visit("preset", f.preset);
  for (const FidelityField& a : kFidelityFields) {
    switch (a.type) {
      case FidelityFieldType::choice:
        visit(a.key, std::string(a.choices[a.choice_of(f)]));
        break;
      case FidelityFieldType::integer:
        visit(a.key, f.*a.integer);
        break;
      case FidelityFieldType::number:
        visit(a.key, f.*a.number);
        break;
      case FidelityFieldType::flag:
        visit(a.key, f.*a.flag);
        break;
    }
  }
}

}  // namespace foresight
