#include "foresight/model/calibration.hpp"

#include <yaml-cpp/yaml.h>

#include "foresight/core/error.hpp"
#include "io/yaml_map.hpp"

namespace foresight {
namespace {

IrLookupModel read_ir_lookup(io::YamlMap map) {
  IrLookupModel model;
  model.surface = map.text("surface", model.surface);
  model.pooled = map.boolean("pooled", false);
  const std::vector<double> distances = map.numbers("distances_m", 0.0, 10.0);
  const YAML::Node sensors = map.sequence("sensors");
  if (sensors.size() != kIrSensorCount)
    throw InputError(map.where(sensors) + ": ir_lookup.sensors must list " +
                     std::to_string(kIrSensorCount) + " tables, found " +
                     std::to_string(sensors.size()));
  for (int i = 0; i < kIrSensorCount; ++i) {
    io::YamlMap table(sensors[static_cast<std::size_t>(i)], map.file(),
                      "ir_lookup.sensors[" + std::to_string(i) + "]");
    std::vector<double> reading = table.numbers("reading", 0.0, kIrMaxReading);
    std::vector<double> noise = table.numbers("noise_amplitude", 0.0, kIrMaxReading);
    table.finish();
    model.sensors[i] = IrLookupTable(distances, std::move(reading), std::move(noise),
                                     map.where(sensors[static_cast<std::size_t>(i)]));
  }
  map.finish();
  return model;
}

// Keys added after the first files were written: optional, their defaults give the old model.
bool ray_field_optional(const IrRayField& f) {
  return f.member == &IrRayParameters::falloff_shape ||
         f.member == &IrRayParameters::angle_knee_exponent;
}

IrRayModel read_ir_ray(io::YamlMap map) {
  IrRayModel model;
  model.max_range_m = map.number("max_range_m", 1e-3, 2.0, model.max_range_m);
  io::YamlMap surfaces = map.map("reflectance");
  model.reflectance.clear();
  for (const auto& kv : map.keys_of("reflectance"))
    model.reflectance[kv] = surfaces.number(kv, 0.0, 10.0);
  surfaces.finish();
  const YAML::Node sensors = map.sequence("sensors");
  if (sensors.size() != kIrSensorCount)
    throw InputError(map.where(sensors) + ": ir_ray.sensors must list 8 sensors, found " +
                     std::to_string(sensors.size()));
  for (int i = 0; i < kIrSensorCount; ++i) {
    io::YamlMap s(sensors[static_cast<std::size_t>(i)], map.file(),
                  "ir_ray.sensors[" + std::to_string(i) + "]");
    for (const IrRayField& f : kIrRayFields) {
      double& field = model.sensors[i].*f.member;
      field =
          ray_field_optional(f) ? s.number(f.key, -1e7, 1e7, field) : s.number(f.key, -1e7, 1e7);
    }
    s.finish();
  }
  map.finish();
  model.validate(map.where(sensors));
  return model;
}

SpreadCalibration read_spread(io::YamlMap map) {
  SpreadCalibration s;
  s.present = true;
  s.tracking_position_sd_m = map.number("tracking_position_sd_m", 0.0, 0.1);
  s.tracking_heading_sd_rad = map.number("tracking_heading_sd_rad", 0.0, 1.0);
  s.placed_start_position_sd_m = map.number("placed_start_position_sd_m", 0.0, 0.5);
  s.placed_start_heading_sd_rad = map.number("placed_start_heading_sd_rad", 0.0, 3.2);
  io::YamlMap fidelities = map.map("fidelities");
  for (const std::string& preset : map.keys_of("fidelities")) {
    io::YamlMap f = fidelities.map(preset);
    ProcessNoise& noise = s.process[preset];
    noise.wheel_gain_sd = f.number("wheel_gain_sd", 0.0, 1.0);
    noise.ir_gain_sd = f.number("ir_gain_sd", 0.0, 1.0);
    noise.wheel_gain_time_s = f.number("wheel_gain_time_s", 0.0, 3600.0);
    noise.tail_dof = f.number("tail_dof", 0.0, 30.0);
    f.finish();
  }
  fidelities.finish();
  map.finish();
  return s;
}

void write_spread(YAML::Emitter& out, const SpreadCalibration& s) {
  out << YAML::Key << "spread" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "tracking_position_sd_m" << YAML::Value << s.tracking_position_sd_m;
  out << YAML::Key << "tracking_heading_sd_rad" << YAML::Value << s.tracking_heading_sd_rad;
  out << YAML::Key << "placed_start_position_sd_m" << YAML::Value << s.placed_start_position_sd_m;
  out << YAML::Key << "placed_start_heading_sd_rad" << YAML::Value << s.placed_start_heading_sd_rad;
  out << YAML::Key << "fidelities" << YAML::Value << YAML::BeginMap;
  for (const auto& [preset, noise] : s.process) {
    out << YAML::Key << preset << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "wheel_gain_sd" << YAML::Value << noise.wheel_gain_sd;
    out << YAML::Key << "ir_gain_sd" << YAML::Value << noise.ir_gain_sd;
    out << YAML::Key << "wheel_gain_time_s" << YAML::Value << noise.wheel_gain_time_s;
    out << YAML::Key << "tail_dof" << YAML::Value << noise.tail_dof;
    out << YAML::EndMap;
  }
  out << YAML::EndMap << YAML::EndMap;
}

}  // namespace

ProcessNoise SpreadCalibration::process_for(const std::string& preset) const {
  const auto it = process.find(preset);
  return it == process.end() ? ProcessNoise{} : it->second;
}

Calibration load_calibration(const std::string& path) {
  io::YamlMap root(io::load_yaml_file(path), path, "calibration");
  Calibration c;
  c.source = path;
  c.produced_by = root.text("produced_by", "");
  io::YamlMap motor = root.map("motor");
  c.motor.steps_per_revolution = motor.number("steps_per_revolution", 1.0, 1e6);
  c.motor.max_speed_steps_s = motor.number("max_speed_steps_s", 1.0, 1e6);
  c.motor.wheel_speed_noise_steps_s = motor.number("wheel_speed_noise_steps_s", 0.0, 1e4);
  c.motor.lag_time_constant_s = motor.number("lag_time_constant_s", 0.0, 10.0, 0.0);
  motor.finish();
  if (root.has("wheels")) {
    io::YamlMap wheels = root.map("wheels");
    c.wheels.present = true;
    c.wheels.left_wheel_radius_m = wheels.number("left_wheel_radius_m", 1e-3, 1.0);
    c.wheels.right_wheel_radius_m = wheels.number("right_wheel_radius_m", 1e-3, 1.0);
    c.wheels.wheel_separation_m = wheels.number("wheel_separation_m", 1e-3, 2.0);
    wheels.finish();
  }
  if (root.has("tracking")) {
    io::YamlMap tracking = root.map("tracking");
    c.tracking.pivot_x_m = tracking.number("pivot_x_m", -1.0, 1.0, 0.0);
    c.tracking.pivot_y_m = tracking.number("pivot_y_m", -1.0, 1.0, 0.0);
    tracking.finish();
  }
  c.ir_lookup = read_ir_lookup(root.map("ir_lookup"));
  if (root.has("ir_ray")) {
    c.ir_ray = read_ir_ray(root.map("ir_ray"));
    c.has_ir_ray = true;
  }
  if (root.has("spread")) c.spread = read_spread(root.map("spread"));
  root.finish();
  return c;
}

std::string format_calibration_yaml(const Calibration& c) {
  YAML::Emitter out;
  out.SetDoublePrecision(10);
  out << YAML::BeginMap;
  out << YAML::Key << "produced_by" << YAML::Value << YAML::DoubleQuoted << c.produced_by;
  out << YAML::Key << "motor" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "steps_per_revolution" << YAML::Value << c.motor.steps_per_revolution;
  out << YAML::Key << "max_speed_steps_s" << YAML::Value << c.motor.max_speed_steps_s;
  out << YAML::Key << "wheel_speed_noise_steps_s" << YAML::Value
      << c.motor.wheel_speed_noise_steps_s;
  out << YAML::Key << "lag_time_constant_s" << YAML::Value << c.motor.lag_time_constant_s;
  out << YAML::EndMap;
  if (c.wheels.present) {
    out << YAML::Key << "wheels" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "left_wheel_radius_m" << YAML::Value << c.wheels.left_wheel_radius_m;
    out << YAML::Key << "right_wheel_radius_m" << YAML::Value << c.wheels.right_wheel_radius_m;
    out << YAML::Key << "wheel_separation_m" << YAML::Value << c.wheels.wheel_separation_m;
    out << YAML::EndMap;
  }
  out << YAML::Key << "tracking" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "pivot_x_m" << YAML::Value << c.tracking.pivot_x_m;
  out << YAML::Key << "pivot_y_m" << YAML::Value << c.tracking.pivot_y_m;
  out << YAML::EndMap;
  const IrLookupModel& ir = c.ir_lookup;
  out << YAML::Key << "ir_lookup" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "surface" << YAML::Value << ir.surface;
  out << YAML::Key << "pooled" << YAML::Value << ir.pooled;
  out << YAML::Key << "distances_m" << YAML::Value << YAML::Flow << ir.sensors[0].distance_m();
  out << YAML::Key << "sensors" << YAML::Value << YAML::BeginSeq;
  for (const IrLookupTable& t : ir.sensors) {
    out << YAML::BeginMap;
    out << YAML::Key << "reading" << YAML::Value << YAML::Flow << t.reading();
    out << YAML::Key << "noise_amplitude" << YAML::Value << YAML::Flow << t.noise_amplitude();
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  if (c.has_ir_ray) {
    IrRayModel ray = c.ir_ray;
    out << YAML::Key << "ir_ray" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "max_range_m" << YAML::Value << ray.max_range_m;
    out << YAML::Key << "reflectance" << YAML::Value << YAML::BeginMap;
    for (const auto& [name, rho] : ray.reflectance) out << YAML::Key << name << YAML::Value << rho;
    out << YAML::EndMap;
    out << YAML::Key << "sensors" << YAML::Value << YAML::BeginSeq;
    for (IrRayParameters& p : ray.sensors) {
      out << YAML::Flow << YAML::BeginMap;
      for (const IrRayField& f : kIrRayFields)
        out << YAML::Key << f.key << YAML::Value << p.*f.member;
      out << YAML::EndMap;
    }
    out << YAML::EndSeq << YAML::EndMap;
  }
  if (c.spread.present) write_spread(out, c.spread);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace foresight
