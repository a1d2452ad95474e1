// `foresight calibrate ir|motion`: fit models to recorded data and write a calibration YAML.
#include <cmath>
#include <cstdio>
#include <map>

#include "cli/verbs.hpp"
#include "foresight/atomic_file.hpp"
#include "foresight/calibration.hpp"
#include "foresight/error.hpp"
#include "foresight/ir_sweep.hpp"

namespace foresight::cli {
namespace {

struct CalibrateIrOptions {
  std::string sweep;
  std::string surface = "arena_wall";
  bool pooled = false;
  std::string base;  ///< calibration whose other sections are kept (default: shipped)
  std::string out_yaml;
  bool json = false;
};

/// RMS (counts) of the face-on readings on `surface` about the lookup model's table.
double lookup_residual_rms(const IrLookupModel& model, const std::vector<SweepReading>& sweep) {
  double sum_sq = 0.0;
  long n = 0;
  for (const SweepReading& r : sweep) {
    if (r.surface != model.surface || r.angle_rad != 0.0) continue;
    const double e = r.reading - model.sensors[r.sensor].reading_at(r.distance_m);
    sum_sq += e * e;
    ++n;
  }
  return n > 0 ? std::sqrt(sum_sq / double(n)) : 0.0;
}

void run_ir(const CalibrateIrOptions& o) {
  require_writable(o.out_yaml);
  const std::vector<SweepReading> sweep = read_sweep(o.sweep);
  Calibration c;  // "none": start from the published motor facts and nothing fitted
  if (o.base != "none")
    c = load_calibration(o.base.empty() ? shipped_path("calibration/epuck.yaml") : o.base);
  c.ir_lookup = fit_lookup_model(sweep, o.surface, o.pooled, o.sweep);
  c.produced_by = command_line();
  const double rms = lookup_residual_rms(c.ir_lookup, sweep);
  write_file_atomically(o.out_yaml, format_calibration_yaml(c));
  if (o.json) {
    nlohmann::json tables = nlohmann::json::array();
    for (const IrLookupTable& t : c.ir_lookup.sensors)
      tables.push_back({{"distance_m", t.distance_m()},
                        {"reading", t.reading()},
                        {"noise_amplitude", t.noise_amplitude()}});
    print_json({{"model", "lookup"},
                {"sweep", o.sweep},
                {"surface", o.surface},
                {"pooled", o.pooled},
                {"parameters", {{"ir_lookup", tables}}},
                {"residual_rms", rms},
                {"out", o.out_yaml}});
  } else {
    std::printf("IR lookup tables (%s, %s) from %s: residual RMS %.2f counts; wrote %s\n",
                o.surface.c_str(), o.pooled ? "pooled" : "per sensor", o.sweep.c_str(), rms,
                o.out_yaml.c_str());
  }
}

void add_calibrate_verb(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("calibrate", "fit sensor or motion models to recorded data");
  cmd->require_subcommand(1);

  auto ir = std::make_shared<CalibrateIrOptions>();
  CLI::App* ir_cmd = cmd->add_subcommand("ir", "IR sensor models from a sweep file");
  ir_cmd->add_option("--sweep", ir->sweep, "sweep CSV (sensor,distance_mm,angle_deg,surface,reading)")
      ->required();
  ir_cmd->add_option("--surface", ir->surface, "surface the lookup table is measured on")
      ->capture_default_str();
  ir_cmd->add_flag("--pooled", ir->pooled, "one table for all sensors instead of one per sensor");
  ir_cmd->add_option("--calibration", ir->base,
                     "calibration whose other sections are kept (default: the shipped one; none: no other fits)");
  ir_cmd->add_option("--out", ir->out_yaml, "calibration YAML to write")->required();
  ir_cmd->add_flag("--json", ir->json, "print one JSON object on stdout");
  ir_cmd->callback([ir] { run_ir(*ir); });
}

const bool registered = register_verb(70, add_calibrate_verb);

}  // namespace

}  // namespace foresight::cli
