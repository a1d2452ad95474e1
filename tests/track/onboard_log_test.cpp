// The robot's on-board log: recorded files read, broken files refused with `file:line: what`.
#include "foresight/track/onboard_log.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>

#include "foresight/core/error.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

using test::expect_input_error;
using test::recorded;

constexpr const char* kHead = "time_s,ir0,ir1,ir2,ir3,ir4,ir5,ir6,ir7,left_steps_s,right_steps_s\n";
constexpr const char* kRow0 = "0.000,59,72,66,58,68,65,74,61,200,200\n";

TEST(OnboardLog, RecordedHealthyRun) {
  const std::string path = recorded("repeats/healthy_00.onboard.csv");
  FORESIGHT_REQUIRE_DATA(path, "the recorded repeats/healthy_00.onboard.csv");
  const OnboardLog log = read_onboard_log(path);
  ASSERT_EQ(log.size(), 2000u);  // 20 s at 10 ms
  ASSERT_EQ(log.ir.size(), 2000u);
  ASSERT_EQ(log.left_steps_s.size(), 2000u);
  ASSERT_EQ(log.right_steps_s.size(), 2000u);
  EXPECT_DOUBLE_EQ(log.t_s.front(), 0.0);
  EXPECT_DOUBLE_EQ(log.t_s.back(), 19.99);
  const std::array<int, kIrSensorCount> first{59, 72, 66, 58, 68, 65, 74, 61};
  EXPECT_EQ(log.ir.front(), first);
  EXPECT_EQ(log.left_steps_s.front(), 200);
  EXPECT_EQ(log.right_steps_s.front(), 200);
  EXPECT_EQ(log.left_steps_s.back(), 102);
  EXPECT_EQ(log.right_steps_s.back(), 233);
  int lo = kIrMaxReading, hi = 0;
  for (const auto& r : log.ir) {
    lo = std::min(lo, *std::min_element(r.begin(), r.end()));
    hi = std::max(hi, *std::max_element(r.begin(), r.end()));
  }
  EXPECT_EQ(lo, 35);  // measured independently (Python csv)
  EXPECT_EQ(hi, 579);
}

TEST(OnboardLog, RecordedLongRun) {
  const std::string path = recorded("long/fault_at_60s_a.onboard.csv");
  FORESIGHT_REQUIRE_DATA(path, "the recorded long/fault_at_60s_a.onboard.csv");
  const OnboardLog log = read_onboard_log(path);
  ASSERT_EQ(log.size(), 12000u);
  EXPECT_DOUBLE_EQ(log.t_s.back(), 119.99);
  int lo = 0, hi = 0;
  for (std::size_t i = 0; i < log.size(); ++i) {
    lo = std::min({lo, log.left_steps_s[i], log.right_steps_s[i]});
    hi = std::max({hi, log.left_steps_s[i], log.right_steps_s[i]});
  }
  EXPECT_EQ(lo, -669);  // measured independently (Python csv)
  EXPECT_EQ(hi, 635);
}

class BrokenOnboardLog : public ::testing::Test {
 protected:
  test::ScratchDir dir;
  std::string write(const std::string& text) { return dir.write("bad.onboard.csv", text); }
  std::string with_row(const std::string& row) {
    return write(std::string(kHead) + kRow0 + row + "\n");
  }
  /// The file with a second row like the first, 10 ms later, but for `assignment`
  /// ("field=value").
  std::string with_field(const std::string& assignment) {
    const std::size_t eq = assignment.find('=');
    std::istringstream names(kHead);
    std::istringstream values("0.010,59,72,66,58,68,65,74,61,200,200");
    std::string name, value, row;
    while (std::getline(names, name, ',') && std::getline(values, value, ',')) {
      if (!name.empty() && name.back() == '\n') name.pop_back();
      row += (row.empty() ? "" : ",") +
             (name == assignment.substr(0, eq) ? assignment.substr(eq + 1) : value);
    }
    return with_row(row);
  }
};

TEST_F(BrokenOnboardLog, EmptyBinaryOrWrongHeader) {
  test::expect_empty_binary_and_wrong_header_refused(
      dir, "bad.onboard.csv", [](const std::string& p) { read_onboard_log(p); },
      std::string("\x7f"
                  "ELF\x02\x01\x01\0\0\0",
                  10),
      "time_s,ir0,ir1,ir2,ir3,ir4,ir5,ir6,ir7,left,right\n", "expected 'time_s,ir0,");
}

TEST_F(BrokenOnboardLog, HeaderOnly) {
  const std::string p = write(kHead);
  expect_input_error([&] { read_onboard_log(p); }, p, 1, "no data rows");
}

TEST_F(BrokenOnboardLog, Truncated) {
  const std::string p = write(std::string(kHead) + kRow0 + "0.010,59,72,66,58,68,65,74,61,200,20");
  expect_input_error([&] { read_onboard_log(p); }, p, 3, "truncated");
}

TEST_F(BrokenOnboardLog, ShortRow) {
  const std::string p = with_row("0.010,59,72,66,58,68,65,74,61,200");
  expect_input_error([&] { read_onboard_log(p); }, p, 3, "row has 10 fields, expected 11");
}

/// A second data row with one field out of its range (BrokenInput::input: "field=value").
class BrokenOnboardLogField : public BrokenOnboardLog,
                              public ::testing::WithParamInterface<test::BrokenInput> {};

TEST_P(BrokenOnboardLogField, IsRefusedAtItsLine) {
  const test::BrokenInput& c = GetParam();
  const std::string p = with_field(c.input);
  expect_input_error([&] { read_onboard_log(p); }, p, c.line, c.fragment);
}

using test::BrokenInput;
INSTANTIATE_TEST_SUITE_P(
    BrokenOnboardLog, BrokenOnboardLogField,
    ::testing::Values(
        BrokenInput{"ReadingOutOfRange", "ir3=4096", 3, "ir3 4096 is outside 0..4095"},
        BrokenInput{"NegativeReading", "ir0=-1", 3, "ir0 -1 is outside 0..4095"},
        BrokenInput{"FractionalReading", "ir1=72.5", 3, "ir1 is not an integer"},
        BrokenInput{"CommandOutOfRange", "right_steps_s=-1001", 3, "-1001 is outside -1000..1000"},
        BrokenInput{"NanTime", "time_s=nan", 3, "time_s is not a finite number"},
        BrokenInput{"TimeBackwards", "time_s=-0.010", 3, "time_s -0.010 does not increase"},
        BrokenInput{"TimeRepeats", "time_s=0.000", 3, "does not increase"}),
    test::broken_input_name);

}  // namespace
}  // namespace foresight
