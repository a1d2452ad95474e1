#include "suite/bench_report.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "foresight/core/error.hpp"

namespace foresight {
namespace {

using nlohmann::json;

constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double number_of(const json& j) { return j.is_number() ? j.get<double>() : kNoValue; }

json fidelity_json(const Fidelity& f) {
  json j = json::object();
  visit_axes(f, [&j](const char* key, const auto& value) { j[key] = value; });
  return j;
}

Fidelity fidelity_from(const json& j) {
  Fidelity f;
  f.name = j.at("name").get<std::string>();
  f.preset = j.value("preset", f.name);
  f.dynamics = j.at("dynamics").get<std::string>() == "rigid_body" ? Dynamics::rigid_body
                                                                   : Dynamics::kinematic;
  f.sensor = j.at("sensor").get<std::string>() == "ray" ? SensorModel::ray : SensorModel::lookup;
  f.rays_per_sensor = j.at("rays_per_sensor").get<int>();
  f.dt_s = j.at("dt_s").get<double>();
  f.substeps = j.at("substeps").get<int>();
  f.sensor_refresh_hz = j.at("sensor_refresh_hz").get<double>();
  f.reading_noise = j.at("reading_noise").get<bool>();
  f.wheel_noise = j.at("wheel_noise").get<bool>();
  return f;
}

json speed_json(const SpeedResult& s) {
  return {{"threads", s.threads},
          {"samples", s.samples},
          {"horizon_s", s.horizon_s},
          {"repeats", s.repeats},
          {"wall_s", s.wall_s},
          {"cpu_s", s.cpu_s},
          {"rollouts_per_s", s.rollouts_per_s},
          {"realtime_factor", s.realtime_factor},
          {"ns_per_robot_step", s.ns_per_robot_step},
          {"cpu_ns_per_robot_step", s.cpu_ns_per_robot_step},
          {"cores_obtained", s.cpu_s / s.wall_s}};
}

SpeedResult speed_from(const json& j) {
  SpeedResult s;
  s.threads = j.at("threads").get<int>();
  s.samples = j.at("samples").get<int>();
  s.horizon_s = j.at("horizon_s").get<double>();
  s.repeats = j.at("repeats").get<int>();
  s.wall_s = number_of(j.at("wall_s"));
  s.cpu_s = number_of(j.at("cpu_s"));
  s.rollouts_per_s = number_of(j.at("rollouts_per_s"));
  s.realtime_factor = number_of(j.at("realtime_factor"));
  s.ns_per_robot_step = number_of(j.at("ns_per_robot_step"));
  s.cpu_ns_per_robot_step = number_of(j.at("cpu_ns_per_robot_step"));
  return s;
}

json level_json(const LevelResult& r) {
  const SpeedResult* one = r.speed_on(1);
  json j = {{"fidelity", r.name},
            {"axis", r.axis},
            {"source", r.source},
            {"available", r.available},
            {"fidelity_settings", fidelity_json(r.fidelity)},
            {"rollouts_per_s", number(one ? one->rollouts_per_s : kNoValue)},
            {"realtime_factor", number(one ? one->realtime_factor : kNoValue)},
            {"ns_per_robot_step", number(one ? one->ns_per_robot_step : kNoValue)},
            {"cpu_ns_per_robot_step", number(one ? one->cpu_ns_per_robot_step : kNoValue)},
            {"speedup_2_threads", number(r.speedup(2))},
            {"parallel_efficiency_2_threads", number(r.speedup(2) / 2.0)},
            {"endpoint_error_m", number(r.endpoint_error_m())},
            {"log_likelihood", number(r.log_likelihood())},
            {"coverage_50", number(r.coverage(0))},
            {"coverage_90", number(r.coverage(1))},
            {"coverage_99", number(r.coverage(2))},
            {"energy_score_m", number(r.energy_score_m())},
            {"auc", number(r.auc())},
            {"measure_wall_s", r.measure_wall_s},
            {"work",
             {{"pilot_cpu_ns_per_robot_step", r.work.pilot_cpu_ns_per_robot_step},
              {"speed_samples", r.work.speed_samples},
              {"accuracy_samples", r.work.accuracy_samples},
              {"detection_samples", r.work.detection_samples},
              {"detection_note", r.work.detection_note}}}};
  if (!r.available) j["unavailable_reason"] = r.unavailable_reason;
  j["speed"] = json::array();
  for (const SpeedResult& s : r.speed) j["speed"].push_back(speed_json(s));
  j["endpoints"] = json::array();
  for (const EndpointAccuracy& e : r.endpoints)
    j["endpoints"].push_back({{"time_s", e.time_s},
                              {"observed_runs", e.observed_runs},
                              {"observed_mean_m", e.observed_mean_m},
                              {"predicted_mean_m", e.predicted_mean_m},
                              {"predicted_cov_m2", e.predicted_cov_m2},
                              {"error_m", e.error_m},
                              {"log_likelihood", number(e.log_likelihood)},
                              {"coverage_50", number(e.coverage[0])},
                              {"coverage_90", number(e.coverage[1])},
                              {"coverage_99", number(e.coverage[2])},
                              {"energy_score_m", number(e.energy_score_m)}});
  j["detection"] = json::array();
  for (const DetectionAccuracy& d : r.detection) {
    json dj = {{"period_s", d.period_s},
               {"available", d.available},
               {"auc", d.available ? number(d.auc) : json(nullptr)},
               {"tpr_at_zero_fpr", d.available ? number(d.tpr_at_zero_fpr) : json(nullptr)},
               {"positives", d.positives},
               {"negatives", d.negatives}};
    if (!d.available) dj["reason"] = d.reason;
    j["detection"].push_back(dj);
  }
  return j;
}

LevelResult level_from(const json& j) {
  LevelResult r;
  r.name = j.at("fidelity").get<std::string>();
  r.axis = j.at("axis").get<std::string>();
  r.source = j.at("source").get<std::string>();
  r.available = j.at("available").get<bool>();
  r.unavailable_reason = j.value("unavailable_reason", "");
  r.fidelity = fidelity_from(j.at("fidelity_settings"));
  r.measure_wall_s = j.at("measure_wall_s").get<double>();
  const json& w = j.at("work");
  r.work.pilot_cpu_ns_per_robot_step = w.at("pilot_cpu_ns_per_robot_step").get<double>();
  r.work.speed_samples = w.at("speed_samples").get<int>();
  r.work.accuracy_samples = w.at("accuracy_samples").get<int>();
  r.work.detection_samples = w.at("detection_samples").get<int>();
  r.work.detection_note = w.at("detection_note").get<std::string>();
  for (const json& s : j.at("speed")) r.speed.push_back(speed_from(s));
  for (const json& e : j.at("endpoints")) {
    EndpointAccuracy a;
    a.time_s = e.at("time_s").get<double>();
    a.observed_runs = e.at("observed_runs").get<int>();
    a.observed_mean_m = e.at("observed_mean_m").get<std::array<double, 2>>();
    a.predicted_mean_m = e.at("predicted_mean_m").get<std::array<double, 2>>();
    a.predicted_cov_m2 = e.at("predicted_cov_m2").get<std::array<std::array<double, 2>, 2>>();
    a.error_m = e.at("error_m").get<double>();
    a.log_likelihood = number_of(e.at("log_likelihood"));
    // Reports written before the spread was measured lack these.
    a.coverage = {number_of(e.value("coverage_50", json())),
                  number_of(e.value("coverage_90", json())),
                  number_of(e.value("coverage_99", json()))};
    a.energy_score_m = number_of(e.value("energy_score_m", json()));
    r.endpoints.push_back(a);
  }
  for (const json& d : j.at("detection")) {
    DetectionAccuracy a;
    a.period_s = d.at("period_s").get<double>();
    a.available = d.at("available").get<bool>();
    a.reason = d.value("reason", "");
    a.auc = number_of(d.at("auc"));
    a.tpr_at_zero_fpr = number_of(d.at("tpr_at_zero_fpr"));
    a.positives = d.at("positives").get<int>();
    a.negatives = d.at("negatives").get<int>();
    r.detection.push_back(a);
  }
  return r;
}

json machine_json(const MachineInfo& m) {
  return {{"cpu_model", m.cpu_model},
          {"hardware_threads", m.hardware_threads},
          {"load_average", m.load_average}};
}

/// `v` with `digits` significant figures; "" for NaN (CSV) or `missing`.
std::string fmt(double v, int digits, const char* missing = "") {
  if (!std::isfinite(v)) return missing;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string fixed(double v, int decimals, const char* missing = "—") {
  if (!std::isfinite(v)) return missing;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

const EndpointAccuracy* endpoint_at(const LevelResult& r, double t) {
  for (const EndpointAccuracy& e : r.endpoints)
    if (std::abs(e.time_s - t) < 1e-9) return &e;
  return nullptr;
}

const DetectionAccuracy* detection_at(const LevelResult& r, double p) {
  for (const DetectionAccuracy& d : r.detection)
    if (std::abs(d.period_s - p) < 1e-9) return &d;
  return nullptr;
}

/// CPU time over wall time of the run on `threads` threads: how many cores it really had.
double cores_obtained(const LevelResult& r, int threads) {
  const SpeedResult* s = r.speed_on(threads);
  return s != nullptr ? s->cpu_s / s->wall_s : kNoValue;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

/// Whether no other available level is at least as fast and as accurate and better in one.
bool pareto_optimal(const LevelResult& r, const std::vector<LevelResult>& all) {
  const SpeedResult* s = r.speed_on(1);
  const double e = r.endpoint_error_m();
  if (!r.available || s == nullptr || !std::isfinite(e)) return false;
  for (const LevelResult& o : all) {
    const SpeedResult* os = o.speed_on(1);
    const double oe = o.endpoint_error_m();
    if (&o == &r || !o.available || os == nullptr || !std::isfinite(oe)) continue;
    const bool no_worse = os->cpu_ns_per_robot_step <= s->cpu_ns_per_robot_step && oe <= e;
    const bool better = os->cpu_ns_per_robot_step < s->cpu_ns_per_robot_step || oe < e;
    if (no_worse && better) return false;
  }
  return true;
}

}  // namespace

std::string level_summary(const LevelResult& r) {
  char line[256];
  if (!r.available) {
    std::snprintf(line, sizeof line, "%-36s not available: %s", r.name.c_str(),
                  r.unavailable_reason.c_str());
    return line;
  }
  const SpeedResult* one = r.speed_on(1);
  std::snprintf(line, sizeof line, "%-36s %8.0f ns/robot-step  error %.1f mm  AUC %.3f  (%.1f s)",
                r.name.c_str(), one ? one->ns_per_robot_step : 0.0, 1e3 * r.endpoint_error_m(),
                r.auc(), r.measure_wall_s);
  return line;
}

double cost_relative_to_minimal(const LevelResult& level, const BenchReport& report) {
  const SpeedResult* one = level.speed_on(1);
  for (const LevelResult& r : report.levels) {
    if (r.name != "minimal" || !r.available) continue;
    const SpeedResult* base = r.speed_on(1);
    if (one == nullptr || base == nullptr || !(base->cpu_ns_per_robot_step > 0.0)) break;
    return one->cpu_ns_per_robot_step / base->cpu_ns_per_robot_step;
  }
  return kNoValue;
}

std::string bench_csv(const BenchReport& report) {
  const BenchSettings& st = report.settings;
  std::ostringstream s;
  s << "level,axis,source,available,dynamics,sensor,rays_per_sensor,dt_s,substeps,sensor_refresh_"
       "hz";
  for (int t : st.speed_threads)
    s << ",rollouts_per_s_" << t << "t,realtime_factor_" << t << "t,ns_per_robot_step_" << t
      << "t,cpu_ns_per_robot_step_" << t << "t";
  for (int t : st.speed_threads)
    if (t != 1) s << ",speedup_" << t << "t";
  s << ",cpu_relative_to_minimal";
  s << ",endpoint_error_m,log_likelihood,coverage_50,coverage_90,coverage_99,energy_score_m";
  for (double t : st.endpoint_times_s)
    s << ",endpoint_error_" << fmt(t, 6) << "s_m,log_likelihood_" << fmt(t, 6) << "s,coverage_90_"
      << fmt(t, 6) << "s,energy_score_" << fmt(t, 6) << "s_m";
  s << ",auc";
  for (double p : st.detection_periods_s)
    s << ",auc_" << fmt(p, 6) << "s,tpr_at_zero_fpr_" << fmt(p, 6) << "s";
  s << ",speed_samples,accuracy_samples,detection_samples,pareto,measure_wall_s\n";
  for (const LevelResult& r : report.levels) {
    const Fidelity& f = r.fidelity;
    s << csv_field(r.name) << "," << r.axis << "," << csv_field(r.source) << ","
      << (r.available ? 1 : 0) << "," << to_string(f.dynamics) << "," << to_string(f.sensor) << ","
      << f.rays_per_sensor << "," << f.dt_s << "," << f.substeps << "," << f.sensor_refresh_hz;
    for (int t : st.speed_threads) {
      const SpeedResult* sp = r.speed_on(t);
      s << "," << fmt(sp ? sp->rollouts_per_s : kNoValue, 6) << ","
        << fmt(sp ? sp->realtime_factor : kNoValue, 6) << ","
        << fmt(sp ? sp->ns_per_robot_step : kNoValue, 6) << ","
        << fmt(sp ? sp->cpu_ns_per_robot_step : kNoValue, 6);
    }
    for (int t : st.speed_threads)
      if (t != 1) s << "," << fmt(r.speedup(t), 4);
    s << "," << fmt(cost_relative_to_minimal(r, report), 6);
    s << "," << fmt(r.endpoint_error_m(), 6) << "," << fmt(r.log_likelihood(), 6);
    for (int level = 0; level < 3; ++level) s << "," << fmt(r.coverage(level), 6);
    s << "," << fmt(r.energy_score_m(), 6);
    for (double t : st.endpoint_times_s) {
      const EndpointAccuracy* e = endpoint_at(r, t);
      s << "," << fmt(e ? e->error_m : kNoValue, 6) << "," << fmt(e ? e->log_likelihood : kNoValue, 6)
        << "," << fmt(e ? e->coverage[1] : kNoValue, 6) << "," << fmt(e ? e->energy_score_m : kNoValue, 6);
    }
    s << "," << fmt(r.auc(), 6);
    for (double p : st.detection_periods_s) {
      const DetectionAccuracy* d = detection_at(r, p);
      const bool ok = d != nullptr && d->available;
      s << "," << fmt(ok ? d->auc : kNoValue, 6) << "," << fmt(ok ? d->tpr_at_zero_fpr : kNoValue, 6);
    }
    s << "," << r.work.speed_samples << "," << r.work.accuracy_samples << ","
      << r.work.detection_samples << "," << (pareto_optimal(r, report.levels) ? 1 : 0) << ","
      << fmt(r.measure_wall_s, 4) << "\n";
  }
  return s.str();
}

std::string scaling_csv(const BenchReport& report) {
  std::ostringstream s;
  s << "level,parameter,value,threads,samples,horizon_s,wall_s,cpu_s,ns_per_robot_step,cpu_ns_per_"
       "robot_step,"
       "rollouts_per_s\n";
  for (const ScalingPoint& p : report.scaling)
    s << csv_field(report.scaling_level) << "," << p.parameter << "," << p.value << ","
      << p.speed.threads << "," << p.speed.samples << "," << p.speed.horizon_s << ","
      << fmt(p.speed.wall_s, 6) << "," << fmt(p.speed.cpu_s, 6) << ","
      << fmt(p.speed.ns_per_robot_step, 6) << "," << fmt(p.speed.cpu_ns_per_robot_step, 6) << ","
      << fmt(p.speed.rollouts_per_s, 6) << "\n";
  return s.str();
}

std::string bench_json(const BenchReport& report) {
  const BenchSettings& st = report.settings;
  json j = {{"data_directory", report.data_directory},
            {"command_line", report.command_line},
            {"settings",
             {{"speed_samples", st.speed_samples},
              {"speed_horizon_s", st.speed_horizon_s},
              {"speed_threads", st.speed_threads},
              {"min_timing_s", st.min_timing_s},
              {"accuracy_samples", st.accuracy_samples},
              {"endpoint_times_s", st.endpoint_times_s},
              {"detection_periods_s", st.detection_periods_s},
              {"detection_samples", st.detection_samples},
              {"smooth_windows", st.smooth_windows},
              {"detection_score", to_string(st.detection_score)},
              {"max_gap_s", st.max_gap_s},
              {"position_noise_m", st.position_noise_m},
              {"seed", st.seed},
              {"accuracy_threads", st.accuracy_threads},
              {"measure_detection", st.measure_detection},
              {"level_budget_s", st.level_budget_s},
              {"preset_budget_s", st.preset_budget_s}}},
            {"speed_start",
             {report.speed_start.x_m, report.speed_start.y_m, report.speed_start.theta_rad}},
            {"machine_before", machine_json(report.machine_before)},
            {"machine_after", machine_json(report.machine_after)},
            {"wall_time_s", report.wall_time_s}};
  j["levels"] = json::array();
  for (const LevelResult& r : report.levels) {
    json l = level_json(r);
    l["pareto"] = pareto_optimal(r, report.levels);
    l["cpu_relative_to_minimal"] = number(cost_relative_to_minimal(r, report));
    j["levels"].push_back(l);
  }
  j["scaling_level"] = report.scaling_level;
  j["scaling"] = json::array();
  for (const ScalingPoint& p : report.scaling)
    j["scaling"].push_back(
        {{"parameter", p.parameter}, {"value", p.value}, {"speed", speed_json(p.speed)}});
  return j.dump(2) + "\n";
}

std::string bench_markdown(const BenchReport& report) {
  const BenchSettings& st = report.settings;
  std::ostringstream s;
  s << "| level | source | ns/robot-step (1 thread, wall) | CPU ns/robot-step | CPU x `minimal` "
       "| rollouts/s (1 thread) | "
       "real-time factor | speedup on 2 threads (cores it got) | endpoint error (mm)";
  for (double t : st.endpoint_times_s) s << " " << fmt(t, 4) << " s";
  s << " | log-likelihood (mean) | 90 % region holds";
  for (double t : st.endpoint_times_s) s << " " << fmt(t, 4) << " s";
  s << " | energy score (mm, mean) | AUC";
  for (double p : st.detection_periods_s) s << " " << fmt(p, 4) << " s";
  s << " | TPR at 0 FPR";
  for (double p : st.detection_periods_s) s << " " << fmt(p, 4) << " s";
  s << " | samples (speed / accuracy / detection) | Pareto |\n"
       "|---|---|---:|---:|---:|---:|---:|---:|---|---:|---|---:|---|---|---|:-:|\n";
  std::ostringstream missing;
  for (const LevelResult& r : report.levels) {
    if (!r.available) {
      missing << "- `" << r.name << "`: " << r.unavailable_reason << "\n";
      continue;
    }
    const SpeedResult* one = r.speed_on(1);
    s << "| `" << r.name << "` | " << r.source << " | "
      << fixed(one ? one->ns_per_robot_step : kNoValue, 0) << " | "
      << fixed(one ? one->cpu_ns_per_robot_step : kNoValue, 0) << " | "
      << fmt(cost_relative_to_minimal(r, report), 3, "—") << " | "
      << fmt(one ? one->rollouts_per_s : kNoValue, 4, "—") << " | "
      << fmt(one ? one->realtime_factor : kNoValue, 4, "—") << " | " << fixed(r.speedup(2), 2) << " ("
      << fixed(cores_obtained(r, 2), 1) << ") |";
    for (std::size_t i = 0; i < st.endpoint_times_s.size(); ++i) {
      const EndpointAccuracy* e = endpoint_at(r, st.endpoint_times_s[i]);
      s << (i ? " / " : " ") << fixed(e ? 1e3 * e->error_m : kNoValue, 1);
    }
    s << " | " << fixed(r.log_likelihood(), 2) << " |";
    for (std::size_t i = 0; i < st.endpoint_times_s.size(); ++i) {
      const EndpointAccuracy* e = endpoint_at(r, st.endpoint_times_s[i]);
      s << (i ? " / " : " ") << fixed(e ? e->coverage[1] : kNoValue, 2);
    }
    s << " | " << fixed(1e3 * r.energy_score_m(), 2) << " |";
    for (std::size_t i = 0; i < st.detection_periods_s.size(); ++i) {
      const DetectionAccuracy* d = detection_at(r, st.detection_periods_s[i]);
      s << (i ? " / " : " ") << fixed(d && d->available ? d->auc : kNoValue, 3);
    }
    s << " |";
    for (std::size_t i = 0; i < st.detection_periods_s.size(); ++i) {
      const DetectionAccuracy* d = detection_at(r, st.detection_periods_s[i]);
      s << (i ? " / " : " ") << fixed(d && d->available ? d->tpr_at_zero_fpr : kNoValue, 2);
    }
    s << " | " << r.work.speed_samples << " / " << r.work.accuracy_samples << " / "
      << (r.work.detection_samples > 0 ? std::to_string(r.work.detection_samples)
                                       : std::string("—"))
      << " | " << (pareto_optimal(r, report.levels) ? "yes" : "") << " |\n";
  }
  if (!missing.str().empty()) s << "\nNot measured:\n" << missing.str();
  if (!report.scaling.empty()) {
    s << "\nScaling of `" << report.scaling_level << "`:\n\n"
      << "| parameter | value | threads | samples | horizon (s) | wall (s) | ns/robot-step (wall) "
         "| CPU "
         "ns/robot-step |\n|---|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const ScalingPoint& p : report.scaling)
      s << "| " << p.parameter << " | " << fmt(p.value, 6) << " | " << p.speed.threads << " | "
        << p.speed.samples << " | " << fmt(p.speed.horizon_s, 6) << " | " << fmt(p.speed.wall_s, 4)
        << " | " << fixed(p.speed.ns_per_robot_step, 0) << " | "
        << fixed(p.speed.cpu_ns_per_robot_step, 0) << " |\n";
  }
  return s.str();
}

std::vector<LevelResult> read_bench_levels(const std::string& json_path) {
  std::ifstream in(json_path);
  if (!in) throw InputError::in_file(json_path, "cannot open");
  try {
    const json j = json::parse(in);
    std::vector<LevelResult> levels;
    for (const json& l : j.at("levels")) levels.push_back(level_from(l));
    return levels;
  } catch (const json::exception& e) {
    throw InputError::in_file(json_path, std::string("not a bench JSON file: ") + e.what());
  }
}

MachineInfo machine_info() {
  MachineInfo m;
  m.hardware_threads = int(std::thread::hardware_concurrency());
  std::ifstream cpu("/proc/cpuinfo");
  for (std::string line; std::getline(cpu, line);)
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos)
        m.cpu_model = line.substr(line.find_first_not_of(" \t", colon + 1));
      break;
    }
  std::ifstream load("/proc/loadavg");
  load >> m.load_average[0] >> m.load_average[1] >> m.load_average[2];
  return m;
}

}  // namespace foresight
