// The suite over several seeds (intervals across seeds) and over a run manifest.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "foresight/core/error.hpp"
#include "foresight/io/atomic_file.hpp"
#include "foresight/model/scene.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "foresight/track/floor_track.hpp"
#include "suite/bench_intervals.hpp"
#include "suite/bench_suite.hpp"
#include "support/bench_support.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {
namespace bench_seeds_test {

/// Small settings for the sample data: a short speed measurement, two times, one period.
BenchSettings quick_settings(int seeds) {
  BenchSettings s = test::quick_speed_settings();
  s.accuracy_samples = 10;
  s.endpoint_times_s = {5.0, 10.0};
  s.detection_samples = 4;
  s.detection_periods_s = {10.0};
  s.seeds = seeds;
  s.accuracy_threads = 1;
  return s;
}

BenchData sample_data(const Scene& scene) {
  return load_bench_data(test::repo_path("data/sample"), "epuck", UpAxis::y,
                         scene.calibration.tracking);
}

/// Every accuracy and detection value of one seed, for comparing bits.
std::vector<std::uint64_t> seed_bits(const SeedAccuracy& a) {
  std::vector<std::uint64_t> bits{a.seed};
  for (const EndpointAccuracy& e : a.endpoints)
    for (double v : {e.error_m, e.log_likelihood, e.coverage[0], e.coverage[1], e.coverage[2],
                     e.energy_score_m, e.predicted_mean_m[0], e.predicted_mean_m[1]})
      bits.push_back(test::double_bits(v));
  for (const DetectionAccuracy& d : a.detection)
    for (double v : {d.auc, d.tpr_at_zero_fpr, double(d.positives), double(d.negatives)})
      bits.push_back(test::double_bits(v));
  return bits;
}

TEST(BenchIntervals, StudentTQuantilesAreTheTables) {
  // t(0.975, dof), from the published tables (4 decimals).
  const std::pair<int, double> table[] = {{1, 12.7062}, {2, 4.3027},  {3, 3.1824},  {4, 2.7764},
                                          {9, 2.2622},  {10, 2.2281}, {30, 2.0423}, {100, 1.9840}};
  for (const auto& [dof, t] : table) {
    EXPECT_NEAR(student_t_central_quantile(0.95, dof), t, 5e-5) << dof;
    EXPECT_NEAR(student_t_central_probability(student_t_central_quantile(0.95, dof), dof), 0.95,
                1e-12)
        << dof;
  }
  EXPECT_EQ(student_t_central_probability(0.0, 3), 0.0);
  EXPECT_THROW(student_t_central_quantile(0.95, 0), InputError);
}

TEST(BenchIntervals, OneValueHasNoIntervalAndEqualValuesAZeroWidthOne) {
  const SeedInterval one = seed_interval({0.25});
  EXPECT_EQ(one.mean, 0.25);
  EXPECT_EQ(one.seeds, 1);
  EXPECT_TRUE(std::isnan(one.low));
  EXPECT_TRUE(std::isnan(one.high));
  const SeedInterval same = seed_interval({0.5, 0.5, 0.5, 0.5});
  EXPECT_EQ(same.low, 0.5);
  EXPECT_EQ(same.high, 0.5);
  // mean 2, s = 1, n = 3: 2 +- 4.3027 / sqrt(3); a NaN (a seed without the value) is left out.
  const SeedInterval three = seed_interval({1.0, NAN, 2.0, 3.0});
  EXPECT_EQ(three.seeds, 3);
  EXPECT_DOUBLE_EQ(three.mean, 2.0);
  EXPECT_NEAR(three.high - three.mean, 4.302653 / std::sqrt(3.0), 1e-6);
  EXPECT_NEAR(three.mean - three.low, 4.302653 / std::sqrt(3.0), 1e-6);
  // Clipped to the value's range: an AUC's interval stays in [0, 1].
  const SeedInterval auc = seed_interval({0.9, 1.0, 1.0}, kShare);
  EXPECT_EQ(auc.high, 1.0);
  EXPECT_GT(auc.low, 0.0);
  EXPECT_LT(auc.low, auc.mean);
  EXPECT_EQ(seed_interval({0.001, 0.002, 0.009}, kNonNegative).low, 0.0);
  const SeedInterval none = seed_interval({NAN});
  EXPECT_TRUE(std::isnan(none.mean));
  EXPECT_EQ(none.seeds, 0);
}

TEST(BenchSeeds, SeveralSeedsGiveAnIntervalAroundTheMeanTheSameForAnyThreads) {
  const Scene scene = load_scene(SceneFiles{});
  const BenchData data = sample_data(scene);
  const auto sim = make_simulator(scene);
  const BenchLevel minimal = bench_levels().front();
  const BenchSettings s = quick_settings(3);
  const LevelResult r = measure_level(minimal, *sim, data, s);
  ASSERT_EQ(r.seeds.size(), 3u);
  std::set<double> errors;
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(r.seeds[k].seed, 1u + k);
    ASSERT_EQ(r.seeds[k].endpoints.size(), 2u);
    errors.insert(r.seeds[k].endpoint_error_m());
  }
  EXPECT_EQ(errors.size(), 3u) << "the seeds should predict different endpoints";
  const SeedInterval e = r.endpoint_error_m();
  EXPECT_EQ(e.seeds, 3);
  EXPECT_DOUBLE_EQ(e.mean, (r.seeds[0].endpoint_error_m() + r.seeds[1].endpoint_error_m() +
                            r.seeds[2].endpoint_error_m()) /
                               3.0);
  EXPECT_LT(e.low, e.mean);
  EXPECT_GT(e.high, e.mean);
  for (const SeedInterval& v : {r.log_likelihood(), r.energy_score_m(), r.coverage(1), r.auc()}) {
    EXPECT_EQ(v.seeds, 3);
    EXPECT_LE(v.low, v.mean);
    EXPECT_GE(v.high, v.mean);
  }

  // The same seeds on two threads: the same bits.
  BenchSettings two = s;
  two.accuracy_threads = 2;
  const LevelResult r2 = measure_level(minimal, *sim, data, two);
  ASSERT_EQ(r2.seeds.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(seed_bits(r2.seeds[k]), seed_bits(r.seeds[k])) << k;

  // A later first seed continues the same sequence: seeds 2, 3 are the seeds 2, 3 above.
  BenchSettings later = quick_settings(2);
  later.seed = 2;
  later.measure_detection = false;
  const LevelResult r3 = measure_level(minimal, *sim, data, later);
  ASSERT_EQ(r3.seeds.size(), 2u);
  EXPECT_EQ(r3.seeds[0].seed, 2u);
  EXPECT_EQ(r3.seeds[1].endpoint_error_m(), r.seeds[2].endpoint_error_m());

  // The report: means with their intervals, and the method, in every format.
  BenchReport report;
  report.settings = s;
  report.levels.push_back(r);
  const nlohmann::json j = nlohmann::json::parse(bench_json(report));
  EXPECT_EQ(j.at("seeds"), nlohmann::json({1, 2, 3}));
  EXPECT_EQ(j.at("interval").at("method"), "student_t");
  EXPECT_EQ(j.at("interval").at("confidence"), 0.95);
  const nlohmann::json& l = j.at("levels").at(0);
  EXPECT_EQ(l.at("endpoint_error_m").get<double>(), e.mean);
  EXPECT_EQ(l.at("endpoint_error_m_low").get<double>(), e.low);
  EXPECT_EQ(l.at("endpoint_error_m_high").get<double>(), e.high);
  EXPECT_EQ(l.at("auc").get<double>(), r.auc().mean);
  EXPECT_TRUE(l.at("auc_low").is_number());
  EXPECT_EQ(l.at("per_seed").size(), 3u);
  EXPECT_EQ(l.at("endpoints").at(1).at("error_m").get<double>(),
            (r.seeds[0].endpoints[1].error_m + r.seeds[1].endpoints[1].error_m +
             r.seeds[2].endpoints[1].error_m) /
                3.0);
  EXPECT_TRUE(l.at("detection").at(0).at("auc_high").is_number());
  const std::string csv = bench_csv(report);
  EXPECT_NE(csv.find(",endpoint_error_m,endpoint_error_m_low,endpoint_error_m_high,"),
            std::string::npos);
  EXPECT_NE(csv.find(",auc,auc_low,auc_high,"), std::string::npos);
  EXPECT_NE(csv.find("Student-t"), std::string::npos);
  const std::string md = bench_markdown(report);
  EXPECT_NE(md.find("seeds 1..3"), std::string::npos) << md;
  EXPECT_NE(md.find("Student-t"), std::string::npos) << md;
  char bracket[64];
  std::snprintf(bracket, sizeof bracket, "%.1f [%.1f, %.1f]", 1e3 * e.mean, 1e3 * e.low,
                1e3 * e.high);
  EXPECT_NE(md.find(bracket), std::string::npos) << bracket << "\n" << md;

  // Read back, the intervals are the same.
  const test::ScratchDir dir;
  write_file_atomically(dir.file("bench.json"), bench_json(report));
  const std::vector<LevelResult> back = read_bench_levels(dir.file("bench.json"));
  ASSERT_EQ(back.size(), 1u);
  ASSERT_EQ(back[0].seeds.size(), 3u);
  EXPECT_EQ(back[0].endpoint_error_m().low, e.low);
  EXPECT_EQ(back[0].auc().high, r.auc().high);

  // A report written before there were seeds holds one seed's values in its levels.
  nlohmann::json old = j;
  for (nlohmann::json& level : old["levels"]) {
    level["endpoints"] = level["per_seed"][0]["endpoints"];
    level["detection"] = level["per_seed"][0]["detection"];
    level.erase("per_seed");
  }
  old["settings"]["seed"] = 7;
  const std::vector<LevelResult> legacy = read_bench_levels(dir.write("old.json", old.dump()));
  ASSERT_EQ(legacy.at(0).seeds.size(), 1u);
  EXPECT_EQ(legacy[0].seeds[0].seed, 7u);
  EXPECT_EQ(legacy[0].endpoint_error_m().mean, r.seeds[0].endpoint_error_m());
}

TEST(BenchSeeds, OneSeedIsTheFirstSeedOfSeveralWithoutAnInterval) {
  const Scene scene = load_scene(SceneFiles{});
  const BenchData data = sample_data(scene);
  const auto sim = make_simulator(scene);
  BenchSettings s = quick_settings(1);
  s.measure_detection = false;
  const LevelResult one = measure_level(bench_levels().front(), *sim, data, s);
  s.seeds = 2;
  const LevelResult two = measure_level(bench_levels().front(), *sim, data, s);
  ASSERT_EQ(one.seeds.size(), 1u);
  EXPECT_EQ(one.endpoint_error_m().mean, two.seeds[0].endpoint_error_m());
  EXPECT_EQ(one.endpoint_error_m().seeds, 1);
  EXPECT_TRUE(std::isnan(one.endpoint_error_m().low));
  EXPECT_TRUE(std::isnan(one.endpoint_error_m().high));

  BenchReport report;
  report.settings = quick_settings(1);
  report.levels.push_back(one);
  const nlohmann::json j = nlohmann::json::parse(bench_json(report));
  const nlohmann::json& l = j.at("levels").at(0);
  EXPECT_TRUE(l.at("endpoint_error_m").is_number());
  EXPECT_TRUE(l.at("endpoint_error_m_low").is_null());
  EXPECT_TRUE(l.at("endpoint_error_m_high").is_null());
  const std::string md = bench_markdown(report);
  EXPECT_NE(md.find("none with one seed"), std::string::npos) << md;
  char plain[64];
  std::snprintf(plain, sizeof plain, "| %.1f | ", 1e3 * one.endpoint_error_m().mean);
  EXPECT_NE(md.find(plain), std::string::npos) << plain << "\n" << md;
  // The CSV leaves the interval's two columns empty.
  const std::string csv = bench_csv(report);
  const std::string header = csv.substr(0, csv.find('\n'));
  const std::string row = csv.substr(csv.find('\n') + 1);
  std::size_t column = 0;
  for (std::size_t at = 0; at < header.find(",endpoint_error_m_low,"); ++at)
    column += header[at] == ',' ? 1 : 0;
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (char c : row) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted) {
      fields.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  ASSERT_GT(fields.size(), column + 2);
  EXPECT_FALSE(fields[column].empty());  // endpoint_error_m
  EXPECT_TRUE(fields[column + 1].empty()) << fields[column + 1];
  EXPECT_TRUE(fields[column + 2].empty()) << fields[column + 2];
}

/// A data directory holding the sample's faulty long run under `name`, no repeats.
std::string long_run_dir(const test::ScratchDir& dir, const std::string& name) {
  std::filesystem::create_directories(dir.file("data/long"));
  std::filesystem::copy_file(test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv"),
                             dir.file("data/long/" + name));
  return dir.file("data");
}

TEST(BenchManifest, TheManifestSaysWhichRunsAreFaulty) {
  const Scene scene = load_scene(SceneFiles{});
  const test::ScratchDir dir;
  const std::string data_dir = long_run_dir(dir, "fault_at_60s_a.tracking.csv");
  const auto sim = make_simulator(scene);
  BenchSettings s = quick_settings(1);
  const auto detect = [&](const std::string& manifest) {
    const BenchData data =
        load_bench_data(data_dir, "epuck", UpAxis::y, scene.calibration.tracking, manifest);
    EXPECT_EQ(data.manifest, manifest);
    EXPECT_EQ(data.long_runs.size(), 1u);
    return measure_detection(*sim, data, s).at(0);
  };
  const DetectionAccuracy by_name = detect("");
  ASSERT_TRUE(by_name.available) << by_name.reason;
  // The same run at its own onset, then relabelled: faulty from 30 s, and healthy.
  const DetectionAccuracy at_60 = detect(
      dir.write("m60.csv", "file,fault_onset_s\ndata/long/fault_at_60s_a.tracking.csv,60\n"));
  EXPECT_EQ(at_60.positives, by_name.positives);
  EXPECT_EQ(at_60.auc, by_name.auc);
  const DetectionAccuracy at_30 = detect(dir.write(
      "m30.csv", "file,fault_onset_s,fault\ndata/long/fault_at_60s_a.tracking.csv,30,left=0.85\n"));
  EXPECT_GT(at_30.positives, at_60.positives);
  EXPECT_EQ(at_30.positives + at_30.negatives, at_60.positives + at_60.negatives);
  const DetectionAccuracy healthy =
      detect(dir.write("mh.csv", "file,fault_onset_s\ndata/long/fault_at_60s_a.tracking.csv,\n"));
  EXPECT_FALSE(healthy.available);
  EXPECT_EQ(healthy.positives, 0);

  // A run whose name says healthy is faulty when the manifest says so.
  const test::ScratchDir renamed;
  const std::string renamed_dir = long_run_dir(renamed, "healthy_a.tracking.csv");
  const BenchData named_healthy =
      load_bench_data(renamed_dir, "epuck", UpAxis::y, scene.calibration.tracking);
  EXPECT_FALSE(named_healthy.long_runs.at(0).onset_s.has_value());
  const BenchData listed = load_bench_data(
      renamed_dir, "epuck", UpAxis::y, scene.calibration.tracking,
      renamed.write("m.csv", "file,fault_onset_s\ndata/long/healthy_a.tracking.csv,60\n"));
  EXPECT_EQ(listed.long_runs.at(0).onset_s, 60.0);
  EXPECT_EQ(measure_detection(*sim, listed, s).at(0).positives, at_60.positives);
}

TEST(BenchManifest, TheCommandTakesAManifestAndRefusesABadOne) {
  const test::ScratchDir dir;
  const std::string sample = test::repo_path("data/sample");
  const std::string manifest = dir.write(
      "runs.csv", "file,fault_onset_s\n" + sample + "/long/fault_at_60s_a.tracking.csv,30\n");
  const std::string out = dir.file("out");
  const test::CommandResult r = test::run_foresight(
      "bench --data " + sample + " --runs " + manifest + " --out " + out +
      " --json --levels minimal --speed-samples 2 --speed-horizon 0.1 --threads-list 1"
      " --min-timing 0 --samples 10 --times 5 --detection-samples 4 --periods 10 --seeds 2"
      " --scaling none --no-figure");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("file names"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("long_runs_manifest"), manifest);
  EXPECT_EQ(j.at("long_runs_onsets_from"), "manifest");
  ASSERT_EQ(j.at("long_runs").size(), 1u);
  EXPECT_EQ(j["long_runs"][0].at("fault_onset_s"), 30.0);
  EXPECT_EQ(j.at("seeds"), nlohmann::json({1, 2}));
  const nlohmann::json& l = j.at("levels").at(0);
  EXPECT_EQ(l.at("per_seed").size(), 2u);
  EXPECT_TRUE(l.at("auc_low").is_number());
  EXPECT_TRUE(l.at("auc_high").is_number());
  // Onset at 30 s: the windows from 30 s on are the faulty ones.
  EXPECT_EQ(l.at("detection").at(0).at("positives"), 9);
  EXPECT_TRUE(std::filesystem::is_regular_file(out + "/bench.csv"));

  // A bad manifest: one line naming its file and line, exit 2, nothing written.
  const std::string bad = dir.write(
      "bad.csv", "file,fault_onset_s\n" + sample + "/long/fault_at_60s_a.tracking.csv,soon\n");
  const std::string bad_out = dir.file("bad_out");
  const std::string listing = test::tree_listing(dir.path());
  const test::CommandResult refused = test::run_foresight(
      "bench --data " + sample + " --runs " + bad + " --out " + bad_out + " --levels minimal");
  test::expect_refused(refused, bad + ":2:");
  EXPECT_FALSE(std::filesystem::exists(bad_out));
  EXPECT_EQ(test::tree_listing(dir.path()), listing) << "a temporary was left behind";
  // A manifest naming a file that is not there.
  const std::string missing =
      dir.write("missing.csv", "file,fault_onset_s\nno_such_run.tracking.csv,\n");
  const test::CommandResult refused_missing = test::run_foresight(
      "bench --data " + sample + " --runs " + missing + " --out " + bad_out + " --levels minimal");
  test::expect_refused(refused_missing, "no_such_run.tracking.csv");
  EXPECT_FALSE(std::filesystem::exists(bad_out));
}

TEST(BenchManifest, SeedsMustBeACount) {
  BenchSettings s;
  s.seeds = 0;
  EXPECT_THROW(validate(s), FieldError);
  const test::ScratchDir dir;
  const test::CommandResult r =
      test::run_foresight("bench --data " + test::repo_path("data/sample") + " --out " +
                          dir.file("out") + " --levels minimal --seeds 0");
  test::expect_refused(r, "--seeds");
  EXPECT_FALSE(std::filesystem::exists(dir.file("out")));
}

}  // namespace bench_seeds_test
}  // namespace
}  // namespace foresight
