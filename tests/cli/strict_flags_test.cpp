// Integer flags are read strictly (a decimal integer in the flag's range and nothing else), and a
// refused value names the flag the user typed, not the library's field.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace foresight {
namespace {

using test::BadCase;
using test::run_foresight;

class IntegerFlagRefused : public ::testing::TestWithParam<BadCase> {};

TEST_P(IntegerFlagRefused, ExitsTwoNamingTheFlag) {
  test::ScratchDir dir;
  test::expect_bad_input_refused(dir, GetParam().args, GetParam().fragment);
}

// Each of these was accepted before: CLI11 reads an unsigned flag with strtoull (so "-1" and
// anything beyond 2^64-1 became 2^64-1) and any integer in base 0 ("0x10" is 16).
INSTANTIATE_TEST_SUITE_P(
    Seeds, IntegerFlagRefused,
    ::testing::Values(
        BadCase{"simulate --pose 0,0,0 --duration 0.1 --seed -1", "--seed: expected a decimal"},
        BadCase{"simulate --pose 0,0,0 --duration 0.1 --seed 18446744073709551616", "--seed"},
        BadCase{"simulate --pose 0,0,0 --duration 0.1 --seed 99999999999999999999999", "--seed"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --seed 0x10", "--seed"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --seed +5", "--seed"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --seed 1e3", "--seed"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --seed ''", "--seed"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --seed ' 5'", "--seed"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --threads -1", "--threads"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --threads 0x2", "--threads"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --threads 4294967297", "--threads"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --samples -1", "--samples"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --samples 0x20", "--samples"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --samples 4294967297", "--samples"},
        BadCase{"calibrate ir --sweep DIR/none.csv --rays -1", "--rays"},
        BadCase{"calibrate spread --repeats DIR/none.csv --tail-dof 0x1", "--tail-dof"},
        BadCase{"calibrate spread --repeats DIR/none.csv --tail-dof 1e1", "--tail-dof"},
        BadCase{"calibrate spread --repeats DIR/none.csv --tail-dof 30.5", "--tail-dof"}));

TEST(StrictIntegerFlags, TakeTheLargestSeedAndReadLeadingZerosAsDecimal) {
  auto r = run_foresight("simulate --pose 0,0,0 --duration 0.1 --seed 18446744073709551615 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["seed"].get<std::uint64_t>(), 18446744073709551615ull);
  // strtoll in base 0 read "010" as 8 (octal).
  r = run_foresight("predict --pose 0,0,0 --horizon 1 --samples 010 --seed 010 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["samples"], 10);
  EXPECT_EQ(j["seed"], 10);
}

#if FORESIGHT_BENCH
TEST(StrictIntegerFlags, AListOfIntegersIsReadStrictlyToo) {
  test::ScratchDir dir;
  const auto r = run_foresight("bench --data " + test::quoted(dir.path()) + " --out " +
                               test::quoted(dir.file("bench")) + " --threads-list 1,-2");
  test::expect_refused(r, "--threads-list");
  EXPECT_FALSE(std::filesystem::exists(dir.file("bench")));
}
#else
// A build without the bench (-DFORESIGHT_BUILD_BENCH=OFF): the verb says so and writes nothing.
TEST(BenchVerb, SaysItIsNotInThisBuild) {
  test::ScratchDir dir;
  const std::string out = dir.file("bench");
  test::expect_refused(run_foresight("bench --levels minimal --out " + test::quoted(out)),
                       "FORESIGHT_BUILD_BENCH=OFF");
  EXPECT_FALSE(std::filesystem::exists(out));
}
#endif

TEST(FlagNames, SpreadPeriodsNameTheFlag) {
  const std::string repeat =
      test::quoted(test::repo_path("data/sample/repeats/healthy_00.tracking.csv"));
  // Was "periods_s must be a whole number of 10 ms control steps": the field, not the flag.
  test::expect_refused(run_foresight("evaluate spread --repeats " + repeat + " --periods 0.005"),
                       "--periods: must be a whole number");
}

TEST(FlagNames, ASpreadFitRefusesAGainTimeItsCalibrationCouldNotLoad) {
  // Was written as wheel_gain_time_s: -5 with exit 0, a file every verb then refused to load.
  test::ScratchDir dir;
  std::string args = "calibrate spread --samples 3 --gain-time -5";
  for (int i = 0; i < 3; ++i)
    args += " --repeats " + test::quoted(test::repo_path("data/sample/repeats/healthy_0" +
                                                         std::to_string(i) + ".tracking.csv"));
  test::expect_bad_input_refused(dir, args, "--gain-time: must be in [0, 3600] s");
}

}  // namespace
}  // namespace foresight
