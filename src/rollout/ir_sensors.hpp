#pragma once
// The IR sensors of the ray-cast fidelities: each sensor casts its rays into the shared
// scenery (ray_caster.hpp: the planar scenery for planar motion, Bullet's otherwise) and turns
// what they see into a reading.
//
// - sensor model `ray`: the cone of rays and the response of foresight/sensor/ir_ray_model.hpp (ray
// j
//   of sensor i leaves the sensor's mounting point at angle phi_j + delta_i from its nominal
//   heading, in the robot's horizontal plane, and is cast up to max_range_m);
// - sensor model `lookup`: one ray along the nominal axis, cast up to the table's last
//   distance d_n; the reading is the lookup table of foresight/sensor/ir_lookup.hpp at the hit
//   distance (d_n when nothing is hit), so that obstacles and any wall shape are seen.
// A sensor whose rays can reach nothing (RayCaster::cast_fan) casts none of them: they would all
// miss, so the reading is the same. A swarm's sensors also see the other robots' shells
// (rollout/robot_shells.hpp: the calibrated 35.5 mm cylinder, in planar and rigid-body motion);
// the lookup model reads a shell's hit through shell_lookup_reading.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/rigid_transform.hpp"
#include "foresight/control/controller.hpp"
#include "foresight/model/scene.hpp"
#include "rollout/ray_caster.hpp"
#include "rollout/robot_shells.hpp"

namespace foresight {

class Rng;

/// Largest number of rays per sensor (Fidelity::rays_per_sensor is validated against it).
inline constexpr int kMaxRaysPerSensor = 64;

/// Where a robot's sensors can be: at their mounting heights for planar (kinematic) motion; for
/// rigid-body motion anywhere from the floor up to the axle height plus the farthest the body
/// reaches from the axle (any tilt).
RayOrigins ray_origins(const RobotModel& robot, Dynamics dynamics);

/// Throws InputError unless a fidelity with the ray sensor model can use the scene's
/// calibration: it must hold an `ir_ray` section (the defaults of IrRayModel are no robot's).
void require_ray_calibration(const Scene& scene);

class IrSensors {
 public:
  /// The sensors of `scene.robot` with the scene fidelity's sensor model and ray count, casting
  /// into `scenery` (shared, read-only). `skip_empty` false casts every ray even where nothing
  /// can be hit (only to test that skipping changes nothing).
  IrSensors(const Scene& scene, std::shared_ptr<const RayCaster> scenery, bool skip_empty = true);

  /// Readings at body pose X_WB: noise drawn from `rng` as the model says (ray: one normal
  /// number per sensor; lookup: one uniform number per sensor), when the fidelity has reading
  /// noise. With `gains` (a rollout's drawn sensor gains, rollout_draw.hpp), each reading's
  /// reflected part (above its nothing-in-range value) is scaled by the sensor's gain. With
  /// `shells`, the rays see them too (their reflectance for this sensor model:
  /// shell_reflectance). The hot path: no allocation, no exception.
  void read(const RigidTransform& X_WB, Rng& rng, ProximityReadings& out,
            const std::array<double, kIrSensorCount>* gains = nullptr,
            const ShellCircles* shells = nullptr) const;

  /// Noise-free mean readings (counts, before rounding and clamping) at X_WB.
  void mean_readings(const RigidTransform& X_WB, std::array<double, kIrSensorCount>& out) const;

  /// What the rays of sensor `i` see at X_WB: fills `hits[0 .. rays(i) - 1]`; with `shells`,
  /// the nearest of the scenery and the shells. Returns the rays whose hit is a shell's (bit j:
  /// ray j; see_shells).
  std::uint64_t cast_rays(const RigidTransform& X_WB, int i, RayHit* hits,
                          const ShellCircles* shells = nullptr) const;

  /// Number of rays of each sensor.
  int rays() const { return rays_; }
  /// Rays are cast this far (metres).
  double range_m() const { return range_m_; }

 private:
  struct Sensor {
    Vec3 position_m{};            // mounting point in B
    std::vector<Vec3> direction;  // each ray's unit direction in B
    IrRayParameters ray;          // ray model parameters
    RayFan fan;                   // ray model fan (angles, weights)
    IrLookupTable table;          // lookup model table
  };
  double mean_reading(const RigidTransform& X_WB, int i) const;

  std::shared_ptr<const RayCaster> scenery_;
  bool lookup_;
  bool noise_;
  bool skip_empty_;
  bool planar_;  // kinematic motion: bodies turn only about the vertical
  int rays_;
  double range_m_;
  std::array<Sensor, kIrSensorCount> sensors_;
};

}  // namespace foresight
