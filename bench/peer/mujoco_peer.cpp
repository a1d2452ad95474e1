#include "peer/mujoco_peer.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "foresight/control/fault.hpp"
#include "foresight/core/error.hpp"
#include "foresight/core/rng.hpp"
#include "foresight/rollout/rollout_draw.hpp"
#include "foresight/sensor/ir_ray_model.hpp"
#include "rollout/arena_geometry.hpp"
#include "rollout/planar_motion.hpp"
#include "sim/bullet/rigid_body_simulator.hpp"

namespace foresight::bench {
namespace {

constexpr double kWallThicknessM = 0.01;

/// MuJoCo prints warnings on stdout, where `--json` output goes: send them to stderr.
void warning_to_stderr(const char* message) {
  std::fprintf(stderr, "MuJoCo warning: %s\n", message);
}

/// The chassis' rest pitch about the axle (rad, positive nose down): the angle at which the rim
/// of the body's bottom disc (radius R, height z_b) touches the floor, for an axle at height
/// r: c cos(a) + R sin(a) = r with c = r - z_b; backwards when the centre of mass is above or
/// behind the axle, forwards when it is ahead of it.
double rest_pitch_rad(double axle_height_m, double bottom_m, double radius_m, double com_x_m) {
  const double c = axle_height_m - bottom_m;
  const double h = std::hypot(c, radius_m);
  if (!(axle_height_m < h)) return 0.0;  // the bottom cannot reach the floor: it stays level
  const double a = std::atan2(radius_m, c) - std::acos(axle_height_m / h);
  return com_x_m > 1e-12 ? a : -a;
}

double mesh_min_z(const TriangleMesh& mesh) {
  double z = INFINITY;
  for (const auto& v : mesh.vertices_m) z = std::min(z, v[2]);
  return mesh.vertices_m.empty() ? 0.0 : z;
}

void inertial_xml(std::ostringstream& s, const RigidInertia& in, double dx, double dy, double dz) {
  const auto& I = in.inertia_kg_m2;
  s << "<inertial pos=\"" << in.com_m[0] - dx << " " << in.com_m[1] - dy << " " << in.com_m[2] - dz
    << "\" mass=\"" << in.mass_kg << "\" fullinertia=\"" << I[0][0] << " " << I[1][1] << " "
    << I[2][2] << " " << I[0][1] << " " << I[0][2] << " " << I[1][2] << "\"/>\n";
}

struct PeerGeometry {
  WheelGeometry wheels;
  double axle_height_m = 0.0;
  double physics_step_s = 0.0;
  double range_m = 0.0;
  std::array<RayFan, kIrSensorCount> fans;
};

PeerGeometry peer_geometry(const Scene& scene, const MujocoPeerSettings& settings) {
  PeerGeometry g;
  g.wheels = effective_wheels(scene.robot, scene.calibration);
  g.axle_height_m = (g.wheels.left_radius_m + g.wheels.right_radius_m) / 2.0;
  g.physics_step_s = scene.fidelity.dt_s / scene.fidelity.substeps;
  g.range_m = scene.calibration.ir_ray.max_range_m;
  for (int i = 0; i < kIrSensorCount; ++i)
    g.fans[i] = make_ray_fan(scene.calibration.ir_ray.sensors[i], settings.rays_per_sensor);
  return g;
}

void robot_xml(std::ostringstream& s, const Scene& scene, const PeerGeometry& g,
               const MujocoPeerSettings& settings) {
  const RobotModel& r = scene.robot;
  const double zb = mesh_min_z(r.body_mesh), rw = g.axle_height_m;
  s << "<body name=\"chassis\" pos=\"0 0 " << rw << "\">\n<freejoint name=\"root\"/>\n";
  inertial_xml(s, r.body_inertia, 0.0, 0.0, rw);
  s << "<geom name=\"body\" type=\"cylinder\" size=\"" << r.body_radius_m << " "
    << (r.body_height_m - zb) / 2.0 << "\" pos=\"0 0 " << (r.body_height_m + zb) / 2.0 - rw
    << "\" friction=\"" << kBodyFriction << " 0.005 0.0001\" priority=\"1\"/>\n";
  for (int i = 0; i < kIrSensorCount; ++i) {
    const IrMount& m = r.ir[i];
    for (int j = 0; j < settings.rays_per_sensor; ++j) {
      const double a = m.heading_rad + g.fans[i].angle_rad[j];
      s << "<site name=\"ir" << i << "_" << j << "\" pos=\"" << m.x_m << " " << m.y_m << " "
        << m.z_m - rw << "\" zaxis=\"" << std::cos(a) << " " << std::sin(a) << " 0\"/>\n";
    }
  }
  const double half_sep = g.wheels.separation_m / 2.0;
  const double radii[2] = {g.wheels.left_radius_m, g.wheels.right_radius_m};
  const char* names[2] = {"left", "right"};
  for (int w = 0; w < 2; ++w) {
    const double y = w == 0 ? half_sep : -half_sep;
    s << "<body name=\"" << names[w] << "_wheel\" pos=\"0 " << y << " 0\">\n";
    inertial_xml(s, r.wheel_inertia[w], 0.0, y, rw);
    s << "<joint name=\"" << names[w] << "_wheel\" type=\"hinge\" axis=\"0 1 0\"/>\n"
      << "<geom name=\"" << names[w] << "_tyre\" type=\"cylinder\" zaxis=\"0 1 0\" size=\""
      << radii[w] << " " << r.wheel_width_m / 2.0 << "\" friction=\"" << kTyreFriction
      << " 0.005 0.0001\" priority=\"1\"/>\n</body>\n";
  }
  s << "</body>\n";
}

void arena_xml(std::ostringstream& s, const Arena& arena, int segments) {
  s << "<geom name=\"floor\" type=\"plane\" size=\"0 0 1\" friction=\"" << kFloorFriction
    << " 0.005 0.0001\"/>\n";
  const double step = 2.0 * M_PI / segments;
  const double half_length = arena.radius_m * std::tan(step / 2.0) * 1.02;  // slight overlap
  for (int k = 0; k < segments; ++k) {
    const double a = (k + 0.5) * step, rc = arena.radius_m + kWallThicknessM / 2.0;
    s << "<geom name=\"wall" << k << "\" type=\"box\" size=\"" << kWallThicknessM / 2.0 << " "
      << half_length << " " << arena.wall_height_m / 2.0 << "\" pos=\"" << rc * std::cos(a) << " "
      << rc * std::sin(a) << " " << arena.wall_height_m / 2.0 << "\" euler=\"0 0 " << a
      << "\" friction=\"" << kSceneryFriction << " 0.005 0.0001\"/>\n";
  }
}

}  // namespace

std::string peer_mjcf(const Scene& scene, const MujocoPeerSettings& settings) {
  const PeerGeometry g = peer_geometry(scene, settings);
  std::ostringstream s;
  s.precision(17);
  s << "<mujoco model=\"foresight_mujoco_peer\">\n<compiler angle=\"radian\"/>\n"
    << "<option timestep=\"" << g.physics_step_s << "\" integrator=\"implicit\" gravity=\"0 0 "
    << -kGravityMps2 << "\">\n<flag sensor=\"disable\"/>\n</option>\n<worldbody>\n";
  arena_xml(s, scene.arena, settings.wall_segments);
  robot_xml(s, scene, g, settings);
  s << "</worldbody>\n<actuator>\n";
  for (const char* w : {"left", "right"})
    s << "<velocity name=\"" << w << "_motor\" joint=\"" << w << "_wheel\" kv=\""
      << settings.servo_gain_nm_s << "\" forcelimited=\"true\" forcerange=\""
      << -kWheelTorqueLimitNm << " " << kWheelTorqueLimitNm << "\"/>\n";
  s << "</actuator>\n<sensor>\n";
  for (int i = 0; i < kIrSensorCount; ++i)
    for (int j = 0; j < settings.rays_per_sensor; ++j)
      s << "<rangefinder name=\"ir" << i << "_" << j << "\" site=\"ir" << i << "_" << j
        << "\" cutoff=\"" << g.range_m << "\"/>\n";
  s << "</sensor>\n</mujoco>\n";
  return s.str();
}

struct MujocoPeer::Model {
  mjModel* m = nullptr;
  PeerGeometry geometry;
  int qpos_adr = 0;
  int steps_per_control = 1;             // physics steps per 10 ms control step
  std::vector<int> rangefinder_site;     // site of rangefinder i * N + j
  std::vector<double> geom_reflectance;  // per geom id; walls only
  std::vector<char> geom_is_wall;
  double rest_pitch_rad = 0.0;
  double free_radius_m = 0.0;
  int rays = 1;

  ~Model() {
    if (m != nullptr) mj_deleteModel(m);
  }
};

namespace {

mjModel* compile_mjcf(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "foresight_peer.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw InputError("MuJoCo peer: cannot make the in-memory model file");
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name)], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (m == nullptr)
    throw InputError(std::string("MuJoCo peer: MuJoCo refused the model: ") + error);
  return m;
}

}  // namespace

MujocoPeer::MujocoPeer(const Scene& scene, const MujocoPeerSettings& settings)
    : scene_(scene), model_(std::make_unique<Model>()) {
  if (!scene.calibration.has_ir_ray)
    throw InputError::in_file(scene.calibration.source,
                              "the MuJoCo peer uses the ray IR model: the calibration needs an "
                              "ir_ray section");
  if (settings.rays_per_sensor < 1 || settings.rays_per_sensor > 64 || settings.wall_segments < 16)
    throw InputError("MuJoCo peer: rays per sensor must be in [1, 64], wall segments >= 16");
  validate(scene.fidelity, "fidelity " + scene.fidelity.name);
  require_circular_wall(scene.arena, "mujoco_peer");
  if (!(scene.robot.body_inertia.mass_kg > 0.0) || !(scene.robot.wheel_inertia[0].mass_kg > 0.0) ||
      !(scene.robot.wheel_inertia[1].mass_kg > 0.0))
    throw InputError::in_file(scene.robot.source, "the MuJoCo peer needs the links' masses");
  mju_user_warning = warning_to_stderr;
  Model& md = *model_;
  md.geometry = peer_geometry(scene, settings);
  md.rays = settings.rays_per_sensor;
  mjcf_ = peer_mjcf(scene, settings);
  md.m = compile_mjcf(mjcf_);
  const mjModel* m = md.m;
  md.qpos_adr = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "root")];
  md.steps_per_control = steps_per_control_period(scene.fidelity) * scene.fidelity.substeps;
  for (int i = 0; i < kIrSensorCount; ++i)
    for (int j = 0; j < md.rays; ++j) {
      const std::string name = "ir" + std::to_string(i) + "_" + std::to_string(j);
      const int sensor = mj_name2id(m, mjOBJ_SENSOR, name.c_str());
      md.rangefinder_site.push_back(m->sensor_objid[sensor]);
    }
  md.geom_reflectance.assign(m->ngeom, 1.0);
  md.geom_is_wall.assign(m->ngeom, 0);
  const double step = 2.0 * M_PI / settings.wall_segments;
  for (int k = 0; k < settings.wall_segments; ++k) {
    const int id = mj_name2id(m, mjOBJ_GEOM, ("wall" + std::to_string(k)).c_str());
    md.geom_is_wall[id] = 1;
    md.geom_reflectance[id] =
        scene.calibration.ir_ray.reflectance_of(scene.arena.surface_at((k + 0.5) * step));
  }
  md.rest_pitch_rad = rest_pitch_rad(md.geometry.axle_height_m, mesh_min_z(scene.robot.body_mesh),
                                     scene.robot.body_radius_m, scene.robot.body_inertia.com_m[0]);
  md.free_radius_m = scene.arena.radius_m - scene.robot.body_radius_m;
}

MujocoPeer::~MujocoPeer() = default;

std::string MujocoPeer::mujoco_version() { return mj_versionString(); }

void MujocoPeer::check_start(const Pose2& pose) const {
  if (!std::isfinite(pose.x_m) || !std::isfinite(pose.y_m) || !std::isfinite(pose.theta_rad))
    throw InputError("start pose is not finite");
  if (std::hypot(pose.x_m, pose.y_m) > model_->free_radius_m + 1e-9)
    throw InputError("start pose is outside the arena for the MuJoCo peer");
}

namespace {

/// Readings of all sensors from the site frames in `d` (what MuJoCo's rangefinders report):
/// each ray's distance becomes a RayHit of foresight's ray model.
void read_rangefinders(const MujocoPeer::Model& md, const Scene& scene, const mjData* d, Rng& rng,
                       ProximityReadings& out) {
  const mjModel* m = md.m;
  std::array<RayHit, 64> hits;
  const bool noise = scene.fidelity.reading_noise;
  for (int i = 0; i < kIrSensorCount; ++i) {
    const IrRayParameters& p = scene.calibration.ir_ray.sensors[i];
    for (int j = 0; j < md.rays; ++j) {
      const int site = md.rangefinder_site[i * md.rays + j];
      const mjtNum* from = d->site_xpos + 3 * site;
      const mjtNum* R = d->site_xmat + 9 * site;
      const mjtNum u[3] = {R[2], R[5], R[8]};
      int geom = -1;
      const double t = mj_ray(m, d, from, u, nullptr, 1, m->site_bodyid[site], &geom);
      RayHit& h = hits[j];
      h = RayHit{};
      if (t < 0.0 || t >= md.geometry.range_m || geom < 0) continue;
      h.hit = true;
      h.distance_m = t;
      h.reflectance = md.geom_reflectance[geom];
      if (md.geom_is_wall[geom]) {
        const double px = from[0] + t * u[0], py = from[1] + t * u[1];
        h.cos_incidence = std::min(1.0, std::abs(u[0] * px + u[1] * py) / std::hypot(px, py));
      } else {
        h.cos_incidence = std::min(1.0, std::abs(u[2]));  // the floor: normal +z
      }
    }
    out[i] =
        noisy_ray_reading(p, mean_ray_reading(p, md.geometry.fans[i], hits.data()), noise, rng);
  }
}

Pose2 chassis_pose(const mjtNum* q) {
  const double w = q[3], x = q[4], y = q[5], z = q[6];
  return {q[0], q[1], std::atan2(2.0 * (x * y + w * z), 1.0 - 2.0 * (y * y + z * z))};
}

}  // namespace

MujocoPeerWorld::MujocoPeerWorld(const MujocoPeer& peer, const Pose2& start)
    : peer_(peer), d_(mj_makeData(peer.model().m)) {
  const MujocoPeer::Model& md = peer.model();
  mjtNum* q = d_->qpos + md.qpos_adr;
  const double half_yaw = start.theta_rad / 2.0, half_pitch = md.rest_pitch_rad / 2.0;
  q[0] = start.x_m;
  q[1] = start.y_m;
  q[2] = md.geometry.axle_height_m;
  // yaw about z, then pitch about the body's y: q = q_yaw q_pitch (w, x, y, z)
  q[3] = std::cos(half_yaw) * std::cos(half_pitch);
  q[4] = -std::sin(half_yaw) * std::sin(half_pitch);
  q[5] = std::cos(half_yaw) * std::sin(half_pitch);
  q[6] = std::sin(half_yaw) * std::cos(half_pitch);
  mj_forward(md.m, d_);
}

MujocoPeerWorld::~MujocoPeerWorld() { mj_deleteData(d_); }

void MujocoPeerWorld::read_sensors(Rng& rng, ProximityReadings& out) const {
  read_rangefinders(peer_.model(), peer_.scene(), d_, rng, out);
}

void MujocoPeerWorld::set_motion(double left_rad_s, double right_rad_s) {
  const MujocoPeer::Model& md = peer_.model();
  const WheelGeometry& g = md.geometry.wheels;
  const double left = g.left_radius_m * left_rad_s, right = g.right_radius_m * right_rad_s;
  const double v = 0.5 * (left + right), w = (right - left) / g.separation_m;
  const double theta = pose().theta_rad;
  mjtNum* root = d_->qvel + md.m->jnt_dofadr[mj_name2id(md.m, mjOBJ_JOINT, "root")];
  root[0] = v * std::cos(theta);
  root[1] = v * std::sin(theta);
  root[2] = 0.0;
  // A free joint's angular velocity is in the body's frame: the world's (0, 0, w) rotated back.
  const mjtNum world_omega[3] = {0.0, 0.0, w};
  mjtNum inverse[4];
  mju_negQuat(inverse, d_->qpos + md.qpos_adr + 3);
  mju_rotVecQuat(root + 3, world_omega, inverse);
  const char* joints[2] = {"left_wheel", "right_wheel"};
  const double spin[2] = {left_rad_s, right_rad_s};
  for (int k = 0; k < 2; ++k)
    d_->qvel[md.m->jnt_dofadr[mj_name2id(md.m, mjOBJ_JOINT, joints[k])]] = spin[k];
  mj_forward(md.m, d_);
}

void MujocoPeerWorld::physics_step(double left_rad_s, double right_rad_s) {
  d_->ctrl[0] = left_rad_s;
  d_->ctrl[1] = right_rad_s;
  mj_step(peer_.model().m, d_);
}

Pose2 MujocoPeerWorld::pose() const { return chassis_pose(d_->qpos + peer_.model().qpos_adr); }

Pose2 MujocoPeer::rollout(const StartPose& from, std::int64_t control_steps, std::uint64_t seed,
                          std::uint64_t stream, std::vector<TraceRow>* trace) const {
  // The peer draws its start as foresight's simulators do; it has no process noise of its own.
  const Pose2 start = draw_rollout(from, ProcessNoise{}, seed, stream).start;
  const Model& md = *model_;
  MujocoPeerWorld world(*this, start);
  const std::unique_ptr<ControllerRun> controller = scene_.controller->start();
  Rng rng(seed, stream);
  MotorResponse motor(scene_.calibration.motor, scene_.fidelity.wheel_noise,
                      md.geometry.physics_step_s);
  ProximityReadings ir{};
  SensorRefresh refresh(scene_.fidelity.sensor_refresh_hz);
  const FaultSchedule schedule(scene_.faults);  // the faults as foresight's simulators apply them
  FaultTimeline faults(schedule, from.t0_s);
  Rng fault_rng(seed, stream + kFaultStreamOffset);
  for (std::int64_t k = 0; k < control_steps; ++k) {
    const FaultEffect& effect = faults.at(k);
    refresh.at_step(k, effect, fault_rng, ir,
                    [&](ProximityReadings& out) { world.read_sensors(rng, out); });
    const WheelCommand cmd =
        motor.set_faulty_command(effect, controller->step(ir, double(k) * kControlPeriodS), rng);
    if (k == 0 && from.moving) {
      motor.settle();
      world.set_motion(motor.left_rad_s(), motor.right_rad_s());
    }
    for (int s = 0; s < md.steps_per_control; ++s) {
      motor.advance();
      world.physics_step(motor.left_rad_s(), motor.right_rad_s());
    }
    if (trace != nullptr) trace->push_back({k + 1, world.pose(), ir, cmd});
  }
  return world.pose();
}

}  // namespace foresight::bench
