// Merging a sweep's results (see study/sweep_merge.hpp).
#include "study/sweep_merge.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <tuple>

#include "core/hash.hpp"
#include "core/rng.hpp"
#include "detect/roc.hpp"
#include "detect/window_fields.hpp"
#include "foresight/core/error.hpp"
#include "foresight/detect/alarms.hpp"
#include "foresight/study/sweep_plan.hpp"
#include "io/input_file.hpp"

namespace foresight {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

/// What one job contributes, reduced from its windows.
struct JobSummary {
  int index = 0;
  std::string group_key;
  std::vector<std::pair<std::string, std::string>> group;
  std::string fault;
  std::vector<double> healthy_scores, faulty_scores;
  int healthy_windows = 0, p_ge_0_1 = 0, p_ge_0_5 = 0;
  int false_alarm_episodes = 0;
  double healthy_s = 0.0, distance_sum_m = 0.0;
  bool has_onset = false;
  std::optional<double> latency_s;
};

/// Largest result file read, in bytes (a job of a day of 1 s windows writes some 20 MB).
constexpr std::uint64_t kMaxResultBytes = std::uint64_t{256} << 20;

std::string read_all(const std::string& path) {
  return io::read_whole_file(path, kMaxResultBytes, "the most a sweep result may hold");
}

JobSummary summarise(const json& r) {
  JobSummary s;
  s.index = r.at("index").get<int>();
  const json& run = r.at("run");
  s.fault = run.at("fault").get<std::string>();
  std::optional<double> onset;
  if (!run.at("onset_s").is_null()) onset = run.at("onset_s").get<double>();
  s.has_onset = onset.has_value();
  AlarmTally tally(onset);
  const auto at = [](const json& w, const char* field) -> const json& {
    return w.at(sweep_window_key(field));
  };
  for (const json& w : r.at("windows")) {
    if (at(w, "skipped").get<bool>()) continue;
    const double t0 = at(w, "t0_s").get<double>(), t1 = at(w, "t1_s").get<double>();
    const double score = at(w, "score").get<double>();
    tally.add(t0, t1, false, at(w, "fault").get<bool>());
    const WindowLabel label = label_window(t0, t1, onset);
    if (label == WindowLabel::faulty) s.faulty_scores.push_back(score);
    if (label != WindowLabel::healthy) continue;
    s.healthy_scores.push_back(score);
    const double p = at(w, "p_value").get<double>();
    s.p_ge_0_1 += p >= 0.1 ? 1 : 0;
    s.p_ge_0_5 += p >= 0.5 ? 1 : 0;
    s.distance_sum_m += at(w, "distance_m").get<double>();
  }
  const RunAlarms& a = tally.alarms();
  s.healthy_windows = a.healthy_windows;
  s.healthy_s = a.healthy_s;
  s.false_alarm_episodes = a.false_alarm_episodes;
  s.latency_s = a.latency_s;
  return s;
}

/// The statistics of one set of jobs (with repeats, as a resample draws them).
struct Statistics {
  double false_alarms_per_h = NAN, share_p_ge_0_1 = NAN, share_p_ge_0_5 = NAN, distance_m = NAN;
  std::map<std::string, double> auc, detected_share, latency_s;  ///< per fault label
};

double auc_of(const std::vector<double>& positives, const std::vector<double>& negatives) {
  if (positives.empty() || negatives.empty()) return NAN;
  std::vector<double> scores(positives);
  scores.insert(scores.end(), negatives.begin(), negatives.end());
  std::vector<bool> faulty(positives.size(), true);
  faulty.resize(scores.size(), false);
  return roc_curve(scores, faulty).auc;
}

Statistics statistics(const std::vector<const JobSummary*>& jobs,
                      const std::vector<std::string>& faults) {
  Statistics st;
  int healthy = 0, p1 = 0, p5 = 0, episodes = 0;
  double healthy_s = 0.0, distance = 0.0;
  std::vector<double> negatives;
  for (const JobSummary* j : jobs) {
    healthy += j->healthy_windows;
    p1 += j->p_ge_0_1;
    p5 += j->p_ge_0_5;
    episodes += j->false_alarm_episodes;
    healthy_s += j->healthy_s;
    distance += j->distance_sum_m;
    negatives.insert(negatives.end(), j->healthy_scores.begin(), j->healthy_scores.end());
  }
  if (healthy > 0) {
    st.false_alarms_per_h = double(episodes) / (healthy_s / 3600.0);
    st.share_p_ge_0_1 = double(p1) / healthy;
    st.share_p_ge_0_5 = double(p5) / healthy;
    st.distance_m = distance / healthy;
  }
  for (const std::string& f : faults) {
    std::vector<double> positives;
    int runs = 0, detected = 0;
    double latency = 0.0;
    for (const JobSummary* j : jobs) {
      if (j->fault != f) continue;
      positives.insert(positives.end(), j->faulty_scores.begin(), j->faulty_scores.end());
      ++runs;
      if (j->latency_s) {
        ++detected;
        latency += *j->latency_s;
      }
    }
    st.auc[f] = auc_of(positives, negatives);
    st.detected_share[f] = runs ? double(detected) / runs : NAN;
    st.latency_s[f] = detected ? latency / detected : NAN;
  }
  return st;
}

/// Estimate and interval of one statistic from the original and the resampled values.
Interval interval_of(double estimate, std::vector<double> resampled) {
  resampled.erase(
      std::remove_if(resampled.begin(), resampled.end(), [](double v) { return std::isnan(v); }),
      resampled.end());
  Interval i;
  i.estimate = estimate;
  if (std::isnan(estimate)) return i;
  const auto [lo, hi] = percentile_interval(resampled);
  i.low = lo;
  i.high = hi;
  return i;
}

std::string cell_number(double v) {
  if (std::isnan(v)) return "";
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string q = "\"";
  for (const char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

/// The row's intervals by column name, in column order.
std::vector<std::pair<std::string, const Interval*>> intervals_of(const SweepRow& r) {
  return {{"false_alarms_per_h", &r.false_alarms_per_h},
          {"share_p_ge_0_1", &r.share_p_ge_0_1},
          {"share_p_ge_0_5", &r.share_p_ge_0_5},
          {"distance_m", &r.distance_m},
          {"auc", &r.auc},
          {"detected_share", &r.detected_share},
          {"latency_s", &r.latency_s}};
}

}  // namespace

std::pair<double, double> percentile_interval(std::vector<double>& values) {
  if (values.empty()) return {NAN, NAN};
  std::sort(values.begin(), values.end());
  const auto at = [&](double q) {
    const double h = q * double(values.size() - 1);
    const auto k = static_cast<std::size_t>(std::floor(h));
    const std::size_t k1 = std::min(k + 1, values.size() - 1);
    return values[k] + (h - double(k)) * (values[k1] - values[k]);
  };
  return {at(0.025), at(0.975)};
}

namespace {

/// The sweep's spec hash and job count, from the marker `results_dir/sweep.json`.
std::pair<std::string, std::size_t> read_marker(const std::string& results_dir) {
  const std::string marker = results_dir + "/sweep.json";
  if (!fs::is_directory(results_dir)) throw InputError::in_file(results_dir, "no such folder");
  if (!fs::is_regular_file(marker))
    throw InputError::in_file(results_dir, "not a sweep's results folder (no sweep.json)");
  std::string hash;
  std::size_t expected = 0;
  try {
    const json m = json::parse(read_all(marker));
    hash = m.at("spec_hash").get<std::string>();
    expected = m.at("jobs").get<std::size_t>();
  } catch (const json::exception&) {
    throw InputError::in_file(marker, "not a sweep's results marker");
  }
  if (expected < 1 || expected > static_cast<std::size_t>(kMaxSweepJobs))
    throw InputError::in_file(marker, "a sweep of " + std::to_string(expected) + " jobs (1 to " +
                                          std::to_string(kMaxSweepJobs) + ")");
  return {hash, expected};
}

/// The summary of result file `f` of the sweep of `spec_hash`, with `expected` jobs.
JobSummary read_result(const std::string& f, const std::string& spec_hash, std::size_t expected) {
  try {
    const json r = json::parse(read_all(f));
    if (r.at("spec_hash").get<std::string>() != spec_hash) {
      throw InputError::in_file(f, "a result of another sweep (spec hash " +
                                       r.at("spec_hash").get<std::string>() + ", the folder's " +
                                       spec_hash + ")");
    }
    const int index = r.at("index").get<int>();
    if (index < 0 || static_cast<std::size_t>(index) >= expected)
      throw InputError::in_file(f, "job index " + std::to_string(index) + " out of range");
    JobSummary s = summarise(r);
    for (const json& g : r.at("group")) {
      s.group.emplace_back(g.at(0).get<std::string>(), g.at(1).get<std::string>());
      s.group_key += s.group.back().first + "=" + s.group.back().second + "\n";
    }
    return s;
  } catch (const json::exception& e) {
    throw InputError::in_file(f, std::string("not a sweep result (") + e.what() + ")");
  }
}

/// Every job's summary, by index; throws when one is missing or given twice.
std::vector<JobSummary> read_results(const std::string& results_dir, const std::string& spec_hash,
                                     std::size_t expected) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(results_dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name != "sweep.json" && e.path().extension() == ".json" &&
        name[0] != '.')
      files.push_back(e.path().string());
  }
  std::vector<std::optional<JobSummary>> by_index(expected);
  for (const std::string& f : files) {
    JobSummary s = read_result(f, spec_hash, expected);
    const auto index = static_cast<std::size_t>(s.index);
    if (by_index[index])
      throw InputError::in_file(f, "a second result of job " + std::to_string(index));
    by_index[index] = std::move(s);
  }
  std::size_t missing = 0, first_missing = 0;
  for (std::size_t k = by_index.size(); k-- > 0;) {
    if (!by_index[k]) {
      ++missing;
      first_missing = k;
    }
  }
  if (missing > 0) {
    throw InputError::in_file(results_dir, std::to_string(missing) + " of " +
                                               std::to_string(expected) +
                                               " jobs have no result (the first: job " +
                                               std::to_string(first_missing) + ")");
  }
  std::vector<JobSummary> jobs;
  for (auto& s : by_index) jobs.push_back(std::move(*s));
  return jobs;
}

/// The rows of one group of jobs: its healthy row, then one per fault label (first-seen order),
/// with bootstrap intervals from `resamples` resamples seeded by the group's `key`.
void add_group_rows(const std::string& key, const std::vector<const JobSummary*>& jobs,
                    int resamples, std::vector<SweepRow>& rows) {
  std::vector<std::string> faults;  // the labels with an onset, first-seen order
  std::map<std::string, std::vector<const JobSummary*>> strata;
  for (const JobSummary* j : jobs) {
    if (j->fault != "none" && std::find(faults.begin(), faults.end(), j->fault) == faults.end())
      faults.push_back(j->fault);
    strata[j->fault].push_back(j);
  }
  const Statistics original = statistics(jobs, faults);
  std::vector<Statistics> boot;
  boot.reserve(static_cast<std::size_t>(resamples));
  Rng rng(fnv1a(key), 0);
  std::vector<const JobSummary*> draw;
  for (int b = 0; b < resamples; ++b) {
    draw.clear();
    for (const auto& [label, members] : strata) {
      for (std::size_t k = 0; k < members.size(); ++k)
        draw.push_back(members[static_cast<std::size_t>(rng.next() % members.size())]);
    }
    boot.push_back(statistics(draw, faults));
  }
  const auto interval = [&](double estimate, auto get) {
    std::vector<double> v;
    v.reserve(boot.size());
    for (const Statistics& s : boot) v.push_back(get(s));
    return interval_of(estimate, std::move(v));
  };
  SweepRow healthy;
  healthy.group = jobs.front()->group;
  healthy.fault = "none";
  healthy.jobs = static_cast<int>(jobs.size());
  for (const JobSummary* j : jobs) healthy.windows += j->healthy_windows;
  healthy.false_alarms_per_h = interval(original.false_alarms_per_h,
                                        [](const Statistics& s) { return s.false_alarms_per_h; });
  healthy.share_p_ge_0_1 =
      interval(original.share_p_ge_0_1, [](const Statistics& s) { return s.share_p_ge_0_1; });
  healthy.share_p_ge_0_5 =
      interval(original.share_p_ge_0_5, [](const Statistics& s) { return s.share_p_ge_0_5; });
  healthy.distance_m =
      interval(original.distance_m, [](const Statistics& s) { return s.distance_m; });
  rows.push_back(healthy);
  for (const std::string& f : faults) {
    SweepRow row;
    row.group = healthy.group;
    row.fault = f;
    for (const JobSummary* j : strata[f]) {
      ++row.jobs;
      row.windows += static_cast<int>(j->faulty_scores.size());
    }
    row.auc = interval(original.auc.at(f), [&](const Statistics& s) { return s.auc.at(f); });
    row.detected_share = interval(original.detected_share.at(f),
                                  [&](const Statistics& s) { return s.detected_share.at(f); });
    row.latency_s =
        interval(original.latency_s.at(f), [&](const Statistics& s) { return s.latency_s.at(f); });
    rows.push_back(row);
  }
}

}  // namespace

SweepTables merge_sweep(const std::string& results_dir, int resamples) {
  SweepTables t;
  t.resamples = resamples;
  std::size_t expected = 0;
  std::tie(t.spec_hash, expected) = read_marker(results_dir);
  const std::vector<JobSummary> jobs = read_results(results_dir, t.spec_hash, expected);
  t.jobs = static_cast<int>(expected);
  // Groups in the order their first job comes.
  std::vector<std::string> order;
  std::map<std::string, std::vector<const JobSummary*>> groups;
  for (const JobSummary& s : jobs) {
    if (!groups.count(s.group_key)) order.push_back(s.group_key);
    groups[s.group_key].push_back(&s);
  }
  if (!order.empty())
    for (const auto& [axis, value] : groups[order.front()].front()->group) t.axes.push_back(axis);
  for (const std::string& key : order) add_group_rows(key, groups[key], resamples, t.rows);
  return t;
}

std::string sweep_csv(const SweepTables& t) {
  std::string out;
  for (const std::string& a : t.axes) out += csv_field(a) + ",";
  out += "fault,jobs,windows";
  for (const auto& [name, unused] : intervals_of(SweepRow{}))
    out += "," + name + "," + name + "_low," + name + "_high";
  out += "\n";
  for (const SweepRow& r : t.rows) {
    for (const auto& [axis, value] : r.group) out += csv_field(value) + ",";
    out += csv_field(r.fault) + "," + std::to_string(r.jobs) + "," + std::to_string(r.windows);
    for (const auto& [name, i] : intervals_of(r)) {
      out +=
          "," + cell_number(i->estimate) + "," + cell_number(i->low) + "," + cell_number(i->high);
    }
    out += "\n";
  }
  return out;
}

std::string sweep_markdown(const SweepTables& t) {
  const auto cell = [](const Interval& i) {
    if (std::isnan(i.estimate)) return std::string("");
    char b[96];
    std::snprintf(b, sizeof b, "%.3g [%.3g, %.3g]", i.estimate, i.low, i.high);
    return std::string(b);
  };
  std::string out = "| ";
  for (const std::string& a : t.axes) out += a + " | ";
  out +=
      "fault | jobs | windows | false alarms / h | p >= 0.1 | p >= 0.5 | distance (m) | AUC | "
      "detected | latency (s) |\n|";
  for (std::size_t k = 0; k < t.axes.size() + 10; ++k) out += "---|";
  out += "\n";
  for (const SweepRow& r : t.rows) {
    out += "| ";
    for (const auto& [axis, value] : r.group) out += value + " | ";
    out += r.fault + " | " + std::to_string(r.jobs) + " | " + std::to_string(r.windows);
    for (const auto& [name, i] : intervals_of(r)) out += " | " + cell(*i);
    out += " |\n";
  }
  out += "\nEstimates on all jobs; in brackets the 95 % percentile bootstrap interval (" +
         std::to_string(t.resamples) +
         " resamples of whole jobs within each fault label). Spec hash " + t.spec_hash + ", " +
         std::to_string(t.jobs) + " jobs.\n";
  return out;
}

std::string sweep_json(const SweepTables& t) {
  const auto interval_json = [](const Interval& i) {
    const auto v = [](double x) { return std::isnan(x) ? json(nullptr) : json(x); };
    return json{{"estimate", v(i.estimate)}, {"low", v(i.low)}, {"high", v(i.high)}};
  };
  json rows = json::array();
  for (const SweepRow& r : t.rows) {
    json group = json::object();
    for (const auto& [axis, value] : r.group) group[axis] = value;
    json row = {{"group", group}, {"fault", r.fault}, {"jobs", r.jobs}, {"windows", r.windows}};
    for (const auto& [name, i] : intervals_of(r)) row[name] = interval_json(*i);
    rows.push_back(row);
  }
  return json{{"spec_hash", t.spec_hash},
              {"jobs", t.jobs},
              {"interval", "95 % percentile bootstrap over whole jobs within each fault label"},
              {"resamples", t.resamples},
              {"axes", t.axes},
              {"rows", rows}}
             .dump(2) +
         "\n";
}

}  // namespace foresight
