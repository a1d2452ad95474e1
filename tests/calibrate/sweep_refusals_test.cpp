// The IR verbs refuse a sensor that does not respond, more surfaces than a sweep may hold, and
// (naming the file and line) a surface the calibration does not know.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_support.hpp"

namespace foresight {
namespace {

/// The sample sweep with each reading of `sensor` replaced by `reading(k)` (k counts them).
std::string sweep_with_sensor(int sensor, const std::function<int(long)>& reading) {
  long k = 0;
  return test::edited_csv(test::repo_path("data/sample/ir_sweep.csv"),
                          [&](std::vector<std::string>& f) {
                            if (std::stoi(f[0]) == sensor) f[4] = std::to_string(reading(k++));
                          });
}

void expect_ir_refused(const test::ScratchDir& dir, const std::string& sweep,
                       const std::string& fragment) {
  test::expect_bad_input_refused(dir, "calibrate ir --sweep " + test::quoted(sweep), fragment);
}

TEST(SweepResponse, RefusesABlindSensor) {
  // Was fitted with exit 0 and "converged": true.
  test::ScratchDir dir;
  const std::string sweep = dir.write("blind.csv", sweep_with_sensor(3, [](long) { return 61; }));
  expect_ir_refused(dir, sweep, "blind.csv: sensor 3 does not respond on 'arena_wall'");
}

TEST(SweepResponse, RefusesASaturatedSensorForTheLookupTablesToo) {
  test::ScratchDir dir;
  const std::string sweep =
      dir.write("saturated.csv", sweep_with_sensor(5, [](long) { return 4095; }));
  test::expect_bad_input_refused(dir, "calibrate ir --model lookup --sweep " + test::quoted(sweep),
                                 "saturated.csv: sensor 5 does not respond on 'arena_wall'");
}

TEST(SweepResponse, RefusesASensorThatReadsOnlyNoise) {
  test::ScratchDir dir;
  std::uint64_t state = 12345;
  const std::string sweep = dir.write("noise.csv", sweep_with_sensor(2, [&](long) {
                                        state =
                                            state * 6364136223846793005ull + 1442695040888963407ull;
                                        return int((state >> 33) % 4096);
                                      }));
  expect_ir_refused(dir, sweep, "noise.csv: sensor 2 does not respond");
}

TEST(SweepSurfaces, RefusesMoreThanTheirMaximumAtTheLineOfTheFirstBeyond) {
  test::ScratchDir dir;
  std::string text = "sensor,distance_mm,angle_deg,surface,reading\n";
  for (int s = 0; s < 5000; ++s) text += "0,10,0,sheet_" + std::to_string(s) + ",500\n";
  const std::string sweep = dir.write("surfaces.csv", text);
  // The header is line 1, sheet_0 line 2: the 65th surface, sheet_64, is on line 66.
  expect_ir_refused(dir, sweep, "surfaces.csv:66: more than 64 distinct surfaces");
}

// A shell sweep (surface epuck_shell) given as a second --sweep: readings falling with distance,
// but `blind`'s all alike.
std::string shell_sweep(int blind) {
  std::string text = "sensor,distance_mm,angle_deg,surface,reading\n";
  for (int s = 0; s < 8; ++s)
    for (int d = 2; d <= 80; d += 6)
      for (int k = 0; k < 3; ++k)
        text += std::to_string(s) + "," + std::to_string(d) + ",0,epuck_shell," +
                std::to_string(s == blind ? 900 : 4000 - 45 * d + k) + "\n";
  return text;
}

TEST(SweepShell, RefusesABlindSensorOnTheShellAndASingleShellCell) {
  test::ScratchDir dir;
  const std::string sheets = test::quoted(test::repo_path("data/sample/ir_sweep.csv"));
  const std::string blind = dir.write("shell.csv", shell_sweep(2));
  test::expect_bad_input_refused(
      dir, "calibrate ir --sweep " + sheets + " --sweep " + test::quoted(blind),
      "shell.csv: sensor 2 does not respond on 'epuck_shell'");
  const std::string one = dir.write("one.csv",
                                    "sensor,distance_mm,angle_deg,surface,reading\n"
                                    "0,10,0,epuck_shell,700\n0,10,0,epuck_shell,710\n");
  test::expect_bad_input_refused(
      dir, "calibrate ir --model ray --sweep " + sheets + " --sweep " + test::quoted(one),
      "one.csv: too few points to fit the reflectance of 'epuck_shell': 1 cell");
  // A bad row of the second file names that file and its line.
  const std::string bad = dir.write("bad.csv", shell_sweep(-1) + "3,10,0,epuck_shell,-4\n");
  test::expect_bad_input_refused(dir, "calibrate ir --sweep " + sheets + " " + test::quoted(bad),
                                 "bad.csv:" + std::to_string(8 * 14 * 3 + 2) + ": reading -4");
}

TEST(EvaluateIr, NamesTheFileAndLineOfASurfaceTheCalibrationLacks) {
  test::ScratchDir dir;
  std::string text = test::read_file(test::repo_path("data/sample/ir_sweep.csv"));
  const long lines = long(std::count(text.begin(), text.end(), '\n'));
  text += "2,10,0,chalkboard,700\n";
  const std::string sweep = dir.write("chalk.csv", text);
  // Was "surface 'chalkboard' has no reflectance in the calibration": no file, no line.
  const test::CommandResult r = test::run_foresight("evaluate ir --sweep " + test::quoted(sweep));
  test::expect_refused(r, "chalk.csv:" + std::to_string(lines + 1) + ": surface 'chalkboard'");
}

}  // namespace
}  // namespace foresight
