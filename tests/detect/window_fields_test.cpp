// The detection window's field table (detect/window_fields.hpp) drives every writer:
// the CSV of detect --out, the JSON of detect --json and --follow, and a sweep's job results
// hold the table's columns and keys, with the table's values.
#include "detect/window_fields.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "study/window_json.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

using nlohmann::json;
using test::quoted;

const std::string kFieldsRun = "data/sample/long/fault_at_60s_a.tracking.csv";

/// The keys the table gives a window's JSON (a scored window, or a skipped one).
std::set<std::string> json_keys(bool skipped) {
  std::set<std::string> keys;
  for (const WindowField& f : window_fields()) {
    if ((f.writers & kWindowJson) == 0) continue;
    if (!skipped && f.defined == WindowFieldDefined::skipped) continue;
    keys.insert(f.json_key);
  }
  return keys;
}

std::set<std::string> keys_of(const json& o) {
  std::set<std::string> keys;
  for (const auto& item : o.items()) keys.insert(item.key());
  return keys;
}

/// Field f of JSON window w, from where the table puts it.
const json& json_value(const json& w, const WindowField& f) {
  const json& v = w.at(f.json_key);
  if (f.json_row >= 0) return v.at(f.json_row).at(f.json_col);
  return f.json_col >= 0 ? v.at(f.json_col) : v;
}

TEST(WindowFields, DetectsCsvAndJsonAreTheTablesColumnsAndValues) {
  const test::ScratchDir dir;
  const std::string csv = dir.file("windows.csv");
  const test::CommandResult r =
      test::run_foresight("detect --tracking " + quoted(test::repo_path(kFieldsRun)) +
                          " --samples 20 --onset 60 --json --out " + quoted(csv));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  std::istringstream lines(test::read_file(csv));
  std::string header;
  std::getline(lines, header);
  EXPECT_EQ(test::split_fields(header), window_columns(kWindowCsv));
  std::size_t k = 0;
  for (std::string line; std::getline(lines, line); ++k) {
    ASSERT_LT(k, j.at("windows").size());
    const json& w = j.at("windows")[k];
    EXPECT_EQ(keys_of(w), json_keys(w.at("skipped").get<bool>())) << k;
    const std::vector<std::string> cells = test::split_fields(line);
    ASSERT_EQ(cells.size(), window_columns(kWindowCsv).size()) << line;
    std::size_t c = 0;
    for (const WindowField& f : window_fields()) {
      if ((f.writers & kWindowCsv) == 0) continue;
      const json& v = json_value(w, f);
      const std::string& cell = cells[c++];
      if (f.type == WindowFieldType::flag)
        EXPECT_EQ(cell == "1", v.get<bool>()) << f.name;
      else
        EXPECT_EQ(std::strtod(cell.c_str(), nullptr), v.get<double>()) << f.name;
    }
  }
  EXPECT_EQ(k, j.at("windows").size());
}

TEST(WindowFields, FollowsWindowRecordsHoldTheTablesKeys) {
  const std::string run = test::repo_path(kFieldsRun);
  const test::CommandResult r = test::run_foresight_fed(
      "cat " + quoted(run), "detect --follow --tracking - --samples 20 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  int windows = 0;
  for (std::string l; std::getline(lines, l);) {
    const json rec = json::parse(l);
    if (rec.at("event") != "window") continue;
    std::set<std::string> expected = json_keys(rec.at("skipped").get<bool>());
    expected.insert({"event", "body", "decided_at_s", "verdict_latency_s"});
    EXPECT_EQ(keys_of(rec), expected);
    ++windows;
  }
  EXPECT_EQ(windows, 12);
}

TEST(WindowFields, ASweepResultHoldsItsFieldsOfTheTable) {
  DetectionWindow w;
  w.t0_s = 10.0;
  w.t1_s = 20.0;
  std::tie(w.score, w.p_value, w.distance_m, w.mahalanobis) = std::make_tuple(3.5, 0.25, 0.02, 1.5);
  w.fault = true;
  const json scored = sweep_window_json(w);
  std::set<std::string> keys;
  for (const SweepWindowField& f : sweep_window_fields()) {
    keys.insert(f.key);
    EXPECT_EQ(scored.at(f.key), window_field_json(window_field(f.window), w)) << f.key;
  }
  EXPECT_EQ(keys_of(scored), keys);
  EXPECT_EQ(scored.at(sweep_window_key("fault")), true);
  w.skipped = true;
  w.fault = false;
  EXPECT_EQ(keys_of(sweep_window_json(w)), (std::set<std::string>{"t0_s", "t1_s", "skipped"}));
}

TEST(WindowFields, NamesAreUniqueAndUnitsSayWhatTheyAre) {
  std::set<std::string> names;
  for (const WindowField& f : window_fields()) {
    EXPECT_TRUE(names.insert(f.name).second) << f.name;
    const std::string name = f.name, unit = f.unit;
    if (unit == "m" || unit == "m2" || unit == "s" || unit == "rad")
      EXPECT_EQ(name.substr(name.size() - unit.size()), unit) << name;
    EXPECT_LE(f.low, f.high) << name;
  }
  EXPECT_THROW(window_field("no_such_field"), std::out_of_range);
  EXPECT_EQ(window_field("fault").type, WindowFieldType::flag);
  EXPECT_EQ(window_field("seed").type, WindowFieldType::unsigned_integer);
}

TEST(WindowFields, TheFaultRuleSaysTheScoreItsThresholdAndItsUnit) {
  DetectorSettings s;
  s.score = DetectionScore::surprise;
  s.threshold = 2.0;
  EXPECT_EQ(fault_rule_text(s), "fault flag: the surprise -log10(p-value) >= 2 (p-value <= 0.01)");
  s.score = DetectionScore::smoothed;
  s.smooth_windows = 5;
  s.threshold = 0.04;
  EXPECT_EQ(fault_rule_text(s),
            "fault flag: the distance averaged over the last 5 windows >= 0.04 m");
  s.score = DetectionScore::mahalanobis;
  s.threshold = 40.0;
  EXPECT_EQ(fault_rule_text(s), "fault flag: the Mahalanobis distance >= 40");
}

}  // namespace
}  // namespace foresight
