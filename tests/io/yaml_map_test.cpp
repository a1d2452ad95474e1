// Strict YAML loading (src/io/yaml_map.cpp): what yaml-cpp accepts silently or cannot bound is
// refused with `file:line: what`, and ordinary text-file variants (BOM, CRLF) are read as usual.
#include "io/yaml_map.hpp"

#include <gtest/gtest.h>

#include <string>

#include "foresight/core/error.hpp"
#include "foresight/model/calibration.hpp"
#include "foresight/model/fidelity.hpp"
#include "io/shipped_files.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

using test::error_of;

/// The message of loading `text` as a fidelity file named bad.yaml, checked to be one line.
std::string yaml_refusal(const test::ScratchDir& dir, const std::string& text) {
  const std::string m = error_of([&] { load_fidelity(dir.write("bad.yaml", text)); });
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  return m;
}

TEST(StrictYaml, RefusesADuplicatedKeyAtItsSecondLine) {
  test::ScratchDir dir;
  // yaml-cpp kept the first value (raycast) and said nothing.
  std::string m = yaml_refusal(dir, "preset: raycast\nsubsteps: 2\npreset: minimal\n");
  EXPECT_NE(m.find("bad.yaml:3: duplicate key 'preset' (first given at line 1)"), std::string::npos)
      << m;
  m = yaml_refusal(dir, "{preset: raycast, preset: minimal}\n");
  EXPECT_NE(m.find("bad.yaml:1: duplicate key 'preset'"), std::string::npos) << m;
  // The same key in two different mappings is fine.
  const std::string two = dir.write("two.yaml", "a: {x: 1, y: 2}\nb: {x: 1, y: 2}\n");
  EXPECT_TRUE(io::load_yaml_file(two).IsMap());
}

TEST(StrictYaml, RefusesADuplicatedKeyInACalibrationSection) {
  test::ScratchDir dir;
  std::string text = test::read_file(shipped_path("calibration/epuck.yaml"));
  const std::string key = "  steps_per_revolution: 1000\n";
  const auto at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  text.insert(at + key.size(), "  steps_per_revolution: 500\n");
  const std::string path = dir.write("c.yaml", text);
  const std::string m = error_of([&] { load_calibration(path); });
  EXPECT_NE(m.find("c.yaml:4: duplicate key 'steps_per_revolution'"), std::string::npos) << m;
}

TEST(StrictYaml, RefusesASecondDocument) {
  test::ScratchDir dir;
  // The second document (substeps: 0) was ignored.
  const std::string m = yaml_refusal(dir, "preset: raycast\n---\nsubsteps: 0\n");
  EXPECT_NE(m.find("bad.yaml:2: holds more than one YAML document"), std::string::npos) << m;
  EXPECT_NE(yaml_refusal(dir, "--- {preset: raycast}\n--- {preset: dynamic}\n").find("bad.yaml:2:"),
            std::string::npos);
  // One document with its explicit markers is one document.
  EXPECT_EQ(load_fidelity(dir.write("one.yaml", "---\npreset: raycast\n...\n")).preset, "raycast");
}

TEST(StrictYaml, RefusesKeysThatAreNotPlainNames) {
  test::ScratchDir dir;
  EXPECT_NE(yaml_refusal(dir, "preset: raycast\n~: 1\n").find("bad.yaml:2: a key is null"),
            std::string::npos);
  EXPECT_NE(yaml_refusal(dir, "preset: raycast\n: 1\n").find("bad.yaml:2: a key is null"),
            std::string::npos);
  EXPECT_NE(yaml_refusal(dir, "\"\": 1\n").find("bad.yaml:1: a key is empty"), std::string::npos);
  EXPECT_NE(yaml_refusal(dir, "? [a, b]\n: 1\n").find("bad.yaml:1: a key is a sequence"),
            std::string::npos);
  EXPECT_NE(yaml_refusal(dir, "? {a: 1}\n: 1\n").find("bad.yaml:1: a key is a mapping"),
            std::string::npos);
  EXPECT_NE(yaml_refusal(dir, "a: &k preset\n*k : raycast\n").find("bad.yaml:2: a key is an alias"),
            std::string::npos);
}

TEST(StrictYaml, RefusesAliasesThatExpandBeyondTheBound) {
  test::ScratchDir dir;
  // The "billion laughs": ten levels of ten aliases each stand for 10^10 nodes.
  std::string text = "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 10; ++i) {
    const std::string prev = "*l" + std::to_string(i - 1);
    text += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) text += (k ? ", " : "") + prev;
    text += "]\n";
  }
  const std::string m = yaml_refusal(dir, text);
  EXPECT_NE(m.find("bad.yaml:6: aliases expand to more than 1000000 nodes"), std::string::npos)
      << m;
  // A few aliases are fine (they reach the reader, which then names the unknown key).
  const std::string small = yaml_refusal(dir, "base: &b raycast\npreset: *b\n");
  EXPECT_NE(small.find("bad.yaml:1: unknown key 'base'"), std::string::npos) << small;
}

TEST(StrictYaml, RefusesAnAliasInsideTheNodeItNames) {
  test::ScratchDir dir;
  const std::string m = yaml_refusal(dir, "a: &loop [1, *loop]\n");
  EXPECT_NE(m.find("bad.yaml:1: alias to an anchor that contains it"), std::string::npos) << m;
}

TEST(StrictYaml, RefusesDeepNestingWithOneLineNamingTheFile) {
  test::ScratchDir dir;
  // 100 000 nested flow sequences, and as many nested block mappings: yaml-cpp's depth guard
  // stops them, and the message names the file (no crash from the recursion).
  std::string m = yaml_refusal(dir, "preset: " + std::string(100000, '[') + "\n");
  EXPECT_NE(m.find("bad.yaml:2: malformed YAML: nested deeper than"), std::string::npos)
      << m.substr(0, 200);
  std::string deep;
  for (int i = 0; i < 100000; ++i) deep += "{a: ";
  m = yaml_refusal(dir, deep + "\n");
  EXPECT_NE(m.find("bad.yaml:2: malformed YAML: nested deeper than"), std::string::npos)
      << m.substr(0, 200);
  std::string block;
  for (int i = 0; i < 3000; ++i) block += std::string(std::size_t(i), ' ') + "k:\n";
  m = yaml_refusal(dir, block);
  EXPECT_NE(m.find("bad.yaml:"), std::string::npos) << m.substr(0, 200);
  EXPECT_NE(m.find(": malformed YAML: nested deeper than"), std::string::npos) << m.substr(0, 200);
}

TEST(StrictYaml, AcceptsAByteOrderMarkAndCrlfLineEnds) {
  test::ScratchDir dir;
  const std::string text = "\xEF\xBB\xBFpreset: raycast\r\nsubsteps: 3\r\n";
  const Fidelity f = load_fidelity(dir.write("bom.yaml", text));
  EXPECT_EQ(f.preset, "raycast");
  EXPECT_EQ(f.substeps, 3);
  // Lines are still counted right with CRLF.
  const std::string m = yaml_refusal(dir, "preset: raycast\r\nsubsteps: 3\r\nsubsteps: 4\r\n");
  EXPECT_NE(m.find("bad.yaml:3: duplicate key 'substeps'"), std::string::npos) << m;
  // The shipped calibration, saved with CRLF and a BOM, loads as it is.
  std::string cal = "\xEF\xBB\xBF";
  for (char c : test::read_file(shipped_path("calibration/epuck.yaml"))) {
    if (c == '\n') cal += '\r';
    cal += c;
  }
  const Calibration crlf = load_calibration(dir.write("crlf.yaml", cal));
  const Calibration plain = load_calibration(shipped_path("calibration/epuck.yaml"));
  EXPECT_EQ(crlf.motor.wheel_speed_noise_steps_s, plain.motor.wheel_speed_noise_steps_s);
  EXPECT_EQ(crlf.ir_lookup.sensors[3].reading(), plain.ir_lookup.sensors[3].reading());
}

TEST(StrictYaml, TheCommandRefusesADuplicateKeyNamingTheFileAndLine) {
  test::ScratchDir dir;
  const std::string fidelity = dir.write("f.yaml", "preset: minimal\npreset: raycast\n");
  test::expect_bad_input_refused(
      dir, "simulate --pose 0,0,0 --duration 0.1 --fidelity " + test::quoted(fidelity),
      "f.yaml:2: duplicate key 'preset'");
  const std::string two = dir.write("two.yaml", "preset: minimal\n---\npreset: raycast\n");
  test::expect_bad_input_refused(
      dir, "simulate --pose 0,0,0 --duration 0.1 --fidelity " + test::quoted(two),
      "two.yaml:2: holds more than one YAML document");
}

}  // namespace
}  // namespace foresight
