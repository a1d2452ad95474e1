#include "suite/bench_report.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <utility>

#include "foresight/core/error.hpp"
#include "suite/bench_intervals.hpp"

namespace foresight {

// The settings as a report's "settings" object records them, each under its member's name
// (nlohmann's field list, at namespace scope for its lookup), the score by its name. The spreads
// (apply_spread's, from the calibration) are not among them.
inline void to_json(nlohmann::json& j, DetectionScore score) { j = to_string(score); }
inline void from_json(const nlohmann::json& j, DetectionScore& score) {
  score = parse_detection_score(j.get<std::string>());
}
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(BenchSettings, speed_samples, speed_horizon_s, speed_threads,
                                   min_timing_s, accuracy_samples, endpoint_times_s,
                                   detection_periods_s, detection_samples, smooth_windows,
                                   detection_score, max_gap_s, position_noise_m, seed, seeds,
                                   accuracy_threads, measure_detection, level_budget_s,
                                   preset_budget_s)

namespace {

using nlohmann::json;

constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

/// The names of the shares of runs in the 50, 90 and 99 % predicted regions (coverage level 0, 1,
/// 2: EndpointAccuracy::coverage, SeedAccuracy::coverage, LevelResult::coverage).
constexpr int kCoverageLevels = 3;
constexpr const char* kCoverageKeys[kCoverageLevels] = {"coverage_50", "coverage_90",
                                                        "coverage_99"};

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
  for (const FidelityField& a : kFidelityFields) {
    if (!j.contains(a.key)) continue;  // a report older than the axis (solver_iterations)
    const json& v = j.at(a.key);
    switch (a.type) {
      case FidelityFieldType::choice:
        a.set_choice(f, v.get<std::string>() == a.choices[1] ? 1 : 0);
        break;
      case FidelityFieldType::integer:
        f.*a.integer = v.get<int>();
        break;
      case FidelityFieldType::number:
        f.*a.number = v.get<double>();
        break;
      case FidelityFieldType::flag:
        f.*a.flag = v.get<bool>();
        break;
    }
  }
  return f;
}

// SpeedResult's fields under their names in the report's "speed" objects: the counts, and the
// measurements (null in a report where undefined); beside them each object holds horizon_s and
// cores_obtained (derived from two measurements, written only).
constexpr std::pair<const char*, int SpeedResult::*> kSpeedCounts[] = {
    {"threads", &SpeedResult::threads},
    {"samples", &SpeedResult::samples},
    {"repeats", &SpeedResult::repeats}};
constexpr std::pair<const char*, double SpeedResult::*> kSpeedMeasurements[] = {
    {"wall_s", &SpeedResult::wall_s},
    {"cpu_s", &SpeedResult::cpu_s},
    {"rollouts_per_s", &SpeedResult::rollouts_per_s},
    {"realtime_factor", &SpeedResult::realtime_factor},
    {"ns_per_robot_step", &SpeedResult::ns_per_robot_step},
    {"cpu_ns_per_robot_step", &SpeedResult::cpu_ns_per_robot_step}};

json speed_json(const SpeedResult& s) {
  json j = {{"horizon_s", s.horizon_s}, {"cores_obtained", s.cpu_s / s.wall_s}};
  for (const auto& [key, member] : kSpeedCounts) j[key] = s.*member;
  for (const auto& [key, member] : kSpeedMeasurements) j[key] = s.*member;
  return j;
}

SpeedResult speed_from(const json& j) {
  SpeedResult s;
  s.horizon_s = j.at("horizon_s").get<double>();
  for (const auto& [key, member] : kSpeedCounts) s.*member = j.at(key).get<int>();
  for (const auto& [key, member] : kSpeedMeasurements) s.*member = number_of(j.at(key));
  return s;
}

/// `key`, `key`_low and `key`_high of `v` (null where undefined).
void put_interval(json& j, const std::string& key, const SeedInterval& v) {
  j[key] = number(v.mean);
  j[key + "_low"] = number(v.low);
  j[key + "_high"] = number(v.high);
}

/// A value of the endpoint at `time_s` across the seeds (NaN for a seed without that time).
template <typename Value>
SeedInterval endpoint_interval(const LevelResult& r, double time_s, Value value, ValueRange range) {
  return r.across_seeds(
      [&](const SeedAccuracy& s) {
        const EndpointAccuracy* e = s.endpoint_at(time_s);
        return e != nullptr ? value(*e) : kNoValue;
      },
      range);
}

/// A value of the detection of period `period_s` across the seeds (NaN for a seed without a ROC).
template <typename Value>
SeedInterval detection_interval(const LevelResult& r, double period_s, Value value) {
  return r.across_seeds(
      [&](const SeedAccuracy& s) {
        const DetectionAccuracy* d = s.detection_at(period_s);
        return d != nullptr ? value(*d) : kNoValue;
      },
      kShare);
}

SeedInterval error_at(const LevelResult& r, double t) {
  return endpoint_interval(
      r, t, [](const EndpointAccuracy& e) { return e.error_m; }, kNonNegative);
}
SeedInterval log_likelihood_at(const LevelResult& r, double t) {
  return endpoint_interval(
      r, t, [](const EndpointAccuracy& e) { return e.log_likelihood; }, kAnyValue);
}
SeedInterval coverage_at(const LevelResult& r, double t, int level) {
  return endpoint_interval(
      r, t, [level](const EndpointAccuracy& e) { return e.coverage[std::size_t(level)]; }, kShare);
}
SeedInterval energy_at(const LevelResult& r, double t) {
  return endpoint_interval(
      r, t, [](const EndpointAccuracy& e) { return e.energy_score_m; }, kNonNegative);
}
SeedInterval auc_at(const LevelResult& r, double p) {
  return detection_interval(r, p, [](const DetectionAccuracy& d) { return d.curve.auc; });
}
SeedInterval tpr_at(const LevelResult& r, double p) {
  return detection_interval(r, p,
                            [](const DetectionAccuracy& d) { return d.curve.tpr_at_zero_fpr; });
}

// EndpointAccuracy's time, error and means under their names in the report's "endpoints"
// objects, for the writer and the reader; beside them the runs, the covariance and the scores.
constexpr std::pair<const char*, double EndpointAccuracy::*> kEndpointValues[] = {
    {"time_s", &EndpointAccuracy::time_s}, {"error_m", &EndpointAccuracy::error_m}};
constexpr std::pair<const char*, std::array<double, 2> EndpointAccuracy::*> kEndpointMeans[] = {
    {"observed_mean_m", &EndpointAccuracy::observed_mean_m},
    {"predicted_mean_m", &EndpointAccuracy::predicted_mean_m}};

json endpoint_json(const EndpointAccuracy& e) {
  json j = {{"observed_runs", e.observed_runs},
            {"predicted_cov_m2", e.predicted_cov_m2},
            {"log_likelihood", number(e.log_likelihood)},
            {"energy_score_m", number(e.energy_score_m)}};
  for (const auto& [key, member] : kEndpointValues) j[key] = e.*member;
  for (const auto& [key, member] : kEndpointMeans) j[key] = e.*member;
  for (int level = 0; level < kCoverageLevels; ++level)
    j[kCoverageKeys[level]] = number(e.coverage[std::size_t(level)]);
  return j;
}

json detection_json(const DetectionAccuracy& d) {
  json dj = {{"period_s", d.period_s},
             {"available", d.available},
             {"auc", d.available ? number(d.curve.auc) : json(nullptr)},
             {"tpr_at_zero_fpr", d.available ? number(d.curve.tpr_at_zero_fpr) : json(nullptr)},
             {"positives", d.curve.positives},
             {"negatives", d.curve.negatives}};
  if (!d.available) dj["reason"] = d.reason;
  return dj;
}

/// One seed's measurements in full, with its means over times and periods.
json seed_json(const SeedAccuracy& a) {
  json j = {{"seed", a.seed},
            {"endpoint_error_m", number(a.endpoint_error_m())},
            {"log_likelihood", number(a.log_likelihood())},
            {"energy_score_m", number(a.energy_score_m())},
            {"auc", number(a.auc())}};
  for (int level = 0; level < kCoverageLevels; ++level)
    j[kCoverageKeys[level]] = number(a.coverage(level));
  j["endpoints"] = json::array();
  for (const EndpointAccuracy& e : a.endpoints) j["endpoints"].push_back(endpoint_json(e));
  j["detection"] = json::array();
  for (const DetectionAccuracy& d : a.detection) j["detection"].push_back(detection_json(d));
  return j;
}

/// The times (or periods) any seed measured, in the first seed's order then any others.
std::vector<double> endpoint_times(const LevelResult& r) {
  std::vector<double> times;
  for (const SeedAccuracy& s : r.seeds)
    for (const EndpointAccuracy& e : s.endpoints) {
      bool seen = false;
      for (double t : times) seen = seen || std::abs(t - e.time_s) < 1e-9;
      if (!seen) times.push_back(e.time_s);
    }
  return times;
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
            {"seeds", r.seeds.size()},
            {"measure_wall_s", r.measure_wall_s},
            {"work",
             {{"pilot_cpu_ns_per_robot_step", r.work.pilot_cpu_ns_per_robot_step},
              {"speed_samples", r.work.speed_samples},
              {"accuracy_samples", r.work.accuracy_samples},
              {"detection_samples", r.work.detection_samples},
              {"detection_note", r.work.detection_note}}}};
  put_interval(j, "endpoint_error_m", r.endpoint_error_m());
  put_interval(j, "log_likelihood", r.log_likelihood());
  for (int level = 0; level < kCoverageLevels; ++level)
    put_interval(j, kCoverageKeys[level], r.coverage(level));
  put_interval(j, "energy_score_m", r.energy_score_m());
  put_interval(j, "auc", r.auc());
  if (!r.available) j["unavailable_reason"] = r.unavailable_reason;
  j["speed"] = json::array();
  for (const SpeedResult& s : r.speed) j["speed"].push_back(speed_json(s));
  // Each time and period across the seeds; what the seeds share (the observed runs, the windows)
  // from the first seed that has it.
  j["endpoints"] = json::array();
  for (double t : endpoint_times(r)) {
    const EndpointAccuracy* first = nullptr;
    for (const SeedAccuracy& s : r.seeds)
      if (first == nullptr) first = s.endpoint_at(t);
    json e = {{"time_s", t},
              {"observed_runs", first->observed_runs},
              {"observed_mean_m", first->observed_mean_m}};
    put_interval(e, "error_m", error_at(r, t));
    put_interval(e, "log_likelihood", log_likelihood_at(r, t));
    for (int level = 0; level < kCoverageLevels; ++level)
      put_interval(e, kCoverageKeys[level], coverage_at(r, t, level));
    put_interval(e, "energy_score_m", energy_at(r, t));
    j["endpoints"].push_back(e);
  }
  j["detection"] = json::array();
  if (!r.seeds.empty())
    for (const DetectionAccuracy& d0 : r.seeds.front().detection) {
      const DetectionAccuracy* first = nullptr;
      for (const SeedAccuracy& s : r.seeds)
        if (first == nullptr) first = s.detection_at(d0.period_s);
      json d = detection_json(first != nullptr ? *first : d0);
      put_interval(d, "auc", auc_at(r, d0.period_s));
      put_interval(d, "tpr_at_zero_fpr", tpr_at(r, d0.period_s));
      j["detection"].push_back(d);
    }
  j["per_seed"] = json::array();
  for (const SeedAccuracy& s : r.seeds) j["per_seed"].push_back(seed_json(s));
  return j;
}

EndpointAccuracy endpoint_from(const json& e) {
  EndpointAccuracy a;
  for (const auto& [key, member] : kEndpointValues) a.*member = e.at(key).get<double>();
  for (const auto& [key, member] : kEndpointMeans)
    a.*member = e.at(key).get<std::array<double, 2>>();
  a.observed_runs = e.at("observed_runs").get<int>();
  a.predicted_cov_m2 = e.at("predicted_cov_m2").get<std::array<std::array<double, 2>, 2>>();
  a.log_likelihood = number_of(e.at("log_likelihood"));
  // Reports written before the spread was measured lack these.
  for (int level = 0; level < kCoverageLevels; ++level)
    a.coverage[std::size_t(level)] = number_of(e.value(kCoverageKeys[level], json()));
  a.energy_score_m = number_of(e.value("energy_score_m", json()));
  return a;
}

DetectionAccuracy detection_from(const json& d) {
  DetectionAccuracy a;
  a.period_s = d.at("period_s").get<double>();
  a.available = d.at("available").get<bool>();
  a.reason = d.value("reason", "");
  a.curve.auc = number_of(d.at("auc"));
  a.curve.tpr_at_zero_fpr = number_of(d.at("tpr_at_zero_fpr"));
  a.curve.positives = d.at("positives").get<int>();
  a.curve.negatives = d.at("negatives").get<int>();
  return a;
}

/// One seed's measurements from `j` (a `per_seed` entry, or a level of a report written before
/// there were seeds, whose seed was `seed`).
SeedAccuracy seed_from(const json& j, std::uint64_t seed) {
  SeedAccuracy a;
  a.seed = j.contains("seed") ? j.at("seed").get<std::uint64_t>() : seed;
  for (const json& e : j.at("endpoints")) a.endpoints.push_back(endpoint_from(e));
  for (const json& d : j.at("detection")) a.detection.push_back(detection_from(d));
  return a;
}

LevelResult level_from(const json& j, std::uint64_t seed) {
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
  if (j.contains("per_seed")) {
    for (const json& s : j.at("per_seed")) r.seeds.push_back(seed_from(s, seed));
  } else {
    r.seeds.push_back(seed_from(j, seed));  // one seed, before there were several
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

/// " [low, high]" of `v` scaled by `scale` with `decimals`, or "" where the interval is undefined.
std::string bracketed(const SeedInterval& v, double scale, int decimals) {
  if (!std::isfinite(v.low) || !std::isfinite(v.high)) return "";
  return " [" + fixed(scale * v.low, decimals) + ", " + fixed(scale * v.high, decimals) + "]";
}

/// The mean of `v` scaled, with its interval when it has one; "—" when it has no mean.
std::string with_interval(const SeedInterval& v, double scale, int decimals) {
  if (!std::isfinite(v.mean)) return "—";
  return fixed(scale * v.mean, decimals) + bracketed(v, scale, decimals);
}

/// The CSV columns of `v`: mean, low, high.
std::string csv_interval(const SeedInterval& v) {
  return fmt(v.mean, 6) + "," + fmt(v.low, 6) + "," + fmt(v.high, 6);
}

/// The CSV header of an interval column `name`: name, name_low, name_high.
std::string csv_interval_header(const std::string& name) {
  return "," + name + "," + name + "_low," + name + "_high";
}

/// The seeds of a report's settings, as text: "1" or "1..3".
std::string seeds_text(const BenchSettings& st) {
  const std::string first = std::to_string(st.seed);
  if (st.seeds <= 1) return first;
  return first + ".." + std::to_string(st.seed + std::uint64_t(st.seeds - 1));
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
  const double e = r.endpoint_error_m().mean;
  if (!r.available || s == nullptr || !std::isfinite(e)) return false;
  for (const LevelResult& o : all) {
    const SpeedResult* os = o.speed_on(1);
    const double oe = o.endpoint_error_m().mean;
    if (&o == &r || !o.available || os == nullptr || !std::isfinite(oe)) continue;
    const bool no_worse = os->cpu_ns_per_robot_step <= s->cpu_ns_per_robot_step && oe <= e;
    const bool better = os->cpu_ns_per_robot_step < s->cpu_ns_per_robot_step || oe < e;
    if (no_worse && better) return false;
  }
  return true;
}

}  // namespace

std::string level_summary(const LevelResult& r) {
  char line[320];
  if (!r.available) {
    std::snprintf(line, sizeof line, "%-36s not available: %s", r.name.c_str(),
                  r.unavailable_reason.c_str());
    return line;
  }
  const SpeedResult* one = r.speed_on(1);
  const SeedInterval error = r.endpoint_error_m();
  const SeedInterval auc = r.auc();
  std::snprintf(
      line, sizeof line, "%-36s %8.0f ns/robot-step  error %.1f mm%s  AUC %.3f%s  (%.1f s)",
      r.name.c_str(), one ? one->ns_per_robot_step : 0.0, 1e3 * error.mean,
      bracketed(error, 1e3, 1).c_str(), auc.mean, bracketed(auc, 1.0, 3).c_str(), r.measure_wall_s);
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
  s << ",cpu_relative_to_minimal,seeds,interval";
  for (const char* name : {"endpoint_error_m", "log_likelihood", "coverage_50", "coverage_90",
                           "coverage_99", "energy_score_m"})
    s << csv_interval_header(name);
  for (double t : st.endpoint_times_s) {
    const std::string at = fmt(t, 6) + "s";
    s << csv_interval_header("endpoint_error_" + at + "_m")
      << csv_interval_header("log_likelihood_" + at) << csv_interval_header("coverage_90_" + at)
      << csv_interval_header("energy_score_" + at + "_m");
  }
  s << csv_interval_header("auc");
  for (double p : st.detection_periods_s)
    s << csv_interval_header("auc_" + fmt(p, 6) + "s")
      << csv_interval_header("tpr_at_zero_fpr_" + fmt(p, 6) + "s");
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
    s << "," << fmt(cost_relative_to_minimal(r, report), 6) << "," << r.seeds.size() << ","
      << csv_field(kSeedIntervalMethod);
    s << "," << csv_interval(r.endpoint_error_m()) << "," << csv_interval(r.log_likelihood());
    for (int level = 0; level < 3; ++level) s << "," << csv_interval(r.coverage(level));
    s << "," << csv_interval(r.energy_score_m());
    for (double t : st.endpoint_times_s)
      s << "," << csv_interval(error_at(r, t)) << "," << csv_interval(log_likelihood_at(r, t))
        << "," << csv_interval(coverage_at(r, t, 1)) << "," << csv_interval(energy_at(r, t));
    s << "," << csv_interval(r.auc());
    for (double p : st.detection_periods_s)
      s << "," << csv_interval(auc_at(r, p)) << "," << csv_interval(tpr_at(r, p));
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
            {"settings", st},
            {"speed_start",
             {report.speed_start.x_m, report.speed_start.y_m, report.speed_start.theta_rad}},
            {"machine_before", machine_json(report.machine_before)},
            {"machine_after", machine_json(report.machine_after)},
            {"wall_time_s", report.wall_time_s}};
  j["seeds"] = json::array();
  for (int k = 0; k < st.seeds; ++k) j["seeds"].push_back(st.seed + std::uint64_t(k));
  j["interval"] = {{"method", "student_t"},
                   {"confidence", 0.95},
                   {"across", "seeds"},
                   {"description", kSeedIntervalMethod},
                   {"undefined", "with one seed: X_low and X_high are null"}};
  j["long_runs_manifest"] =
      report.long_runs_manifest.empty() ? json(nullptr) : json(report.long_runs_manifest);
  j["long_runs_onsets_from"] = report.long_runs_manifest.empty() ? "file names" : "manifest";
  j["long_runs"] = json::array();
  for (const BenchRunInfo& run : report.long_runs)
    j["long_runs"].push_back(
        {{"file", run.file}, {"fault_onset_s", run.onset_s ? json(*run.onset_s) : json(nullptr)}});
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
  s << "Accuracy and detection: the mean over seed" << (st.seeds > 1 ? "s " : " ") << seeds_text(st)
    << "; [low, high]: "
    << (st.seeds > 1 ? std::string(kSeedIntervalMethod) : std::string("none with one seed"))
    << "; per time and period the means only. Speed: seed " << st.seed
    << ", the fastest of each timing's repeats.\n\n";
  s << "| level | source | ns/robot-step (1 thread, wall) | CPU ns/robot-step | CPU x `minimal` "
       "| rollouts/s (1 thread) | "
       "real-time factor | speedup on 2 threads (cores it got) | endpoint error (mm)";
  for (double t : st.endpoint_times_s) s << " " << fmt(t, 4) << " s";
  s << " | endpoint error (mm, mean) [95 %] | log-likelihood (mean) [95 %] | 90 % region holds";
  for (double t : st.endpoint_times_s) s << " " << fmt(t, 4) << " s";
  s << " | 90 % region holds (mean) [95 %] | energy score (mm, mean) [95 %] | AUC";
  for (double p : st.detection_periods_s) s << " " << fmt(p, 4) << " s";
  s << " | AUC (mean) [95 %] | TPR at 0 FPR";
  for (double p : st.detection_periods_s) s << " " << fmt(p, 4) << " s";
  s << " | samples (speed / accuracy / detection) | Pareto |\n"
       "|---|---|---:|---:|---:|---:|---:|---:|---|---:|---:|---|---:|---:|---|---:|---|---|:-:|\n";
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
      << fmt(one ? one->realtime_factor : kNoValue, 4, "—") << " | " << fixed(r.speedup(2), 2)
      << " (" << fixed(cores_obtained(r, 2), 1) << ") |";
    for (std::size_t i = 0; i < st.endpoint_times_s.size(); ++i)
      s << (i ? " / " : " ") << fixed(1e3 * error_at(r, st.endpoint_times_s[i]).mean, 1);
    s << " | " << with_interval(r.endpoint_error_m(), 1e3, 1) << " | "
      << with_interval(r.log_likelihood(), 1.0, 2) << " |";
    for (std::size_t i = 0; i < st.endpoint_times_s.size(); ++i)
      s << (i ? " / " : " ") << fixed(coverage_at(r, st.endpoint_times_s[i], 1).mean, 2);
    s << " | " << with_interval(r.coverage(1), 1.0, 2) << " | "
      << with_interval(r.energy_score_m(), 1e3, 2) << " |";
    for (std::size_t i = 0; i < st.detection_periods_s.size(); ++i)
      s << (i ? " / " : " ") << fixed(auc_at(r, st.detection_periods_s[i]).mean, 3);
    s << " | " << with_interval(r.auc(), 1.0, 3) << " |";
    for (std::size_t i = 0; i < st.detection_periods_s.size(); ++i)
      s << (i ? " / " : " ") << fixed(tpr_at(r, st.detection_periods_s[i]).mean, 2);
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
    // A report from before there were seeds measured its levels with the settings' one seed.
    const std::uint64_t seed =
        j.contains("settings") ? j["settings"].value("seed", std::uint64_t{1}) : std::uint64_t{1};
    std::vector<LevelResult> levels;
    for (const json& l : j.at("levels")) levels.push_back(level_from(l, seed));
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
