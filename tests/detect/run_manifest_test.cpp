// The run manifest: `file,fault_onset_s[,fault]`, relative paths from the manifest's folder.
#include "foresight/detect/run_manifest.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "foresight/core/error.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

TEST(RunManifest, ReadsAManifest) {
  test::ScratchDir dir;
  const std::string m = dir.write("runs.csv", "file,fault_onset_s\nlong/a.csv,60\n\n/abs/b.csv,\n");
  const std::vector<ManifestRun> runs = read_run_manifest(m);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].file, dir.path() + "/long/a.csv");
  ASSERT_TRUE(runs[0].onset_s.has_value());
  EXPECT_DOUBLE_EQ(*runs[0].onset_s, 60.0);
  EXPECT_EQ(runs[1].file, "/abs/b.csv");
  EXPECT_FALSE(runs[1].onset_s.has_value());
  EXPECT_EQ(runs[1].line, 4);
}

TEST(RunManifest, AThirdColumnLabelsTheFault) {
  test::ScratchDir dir;
  const std::string m = dir.write(
      "runs.csv", "file,fault_onset_s,fault\na.csv,60,left=0.85@60\nb.csv,,\nc.csv,30,\n");
  const std::vector<ManifestRun> runs = read_run_manifest(m);
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].fault, "left=0.85@60");
  EXPECT_EQ(runs[1].fault, "none");
  EXPECT_EQ(runs[2].fault, "unlabelled");
  const std::string two = dir.write("two.csv", "file,fault_onset_s\na.csv,60\nb.csv,\n");
  EXPECT_EQ(read_run_manifest(two)[0].fault, "unlabelled");
  EXPECT_EQ(read_run_manifest(two)[1].fault, "none");
}

TEST(RunManifest, RefusesBadManifests) {
  test::ScratchDir dir;
  const auto refused = [&](const std::string& name, const std::string& text,
                           const std::string& where) {
    const std::string path = dir.write(name, text);
    try {
      read_run_manifest(path);
      ADD_FAILURE() << name << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path + where), std::string::npos) << e.what();
    }
  };
  refused("empty.csv", "", ": ");
  refused("header.csv", "path,onset\na.csv,1\n", ":1:");
  refused("short.csv", "file,fault_onset_s\na.csv\n", ":2:");
  refused("nan.csv", "file,fault_onset_s\na.csv,nan\n", ":2:");
  refused("negative.csv", "file,fault_onset_s\na.csv,-1\n", ":2:");
  refused("none.csv", "file,fault_onset_s\n", ": ");
  refused("cut.csv", "file,fault_onset_s\na.csv,6", ":2:");
  refused("healthy_fault.csv", "file,fault_onset_s,fault\na.csv,,left=0.9\n", ":2:");
  refused("two_of_three.csv", "file,fault_onset_s,fault\na.csv,60\n", ":2:");
  refused("binary.csv", std::string("file,fault_onset_s\n\0\1\2,3\n", 25), ":2:");
}

TEST(RunManifest, RefusesARunListedTwiceAndALabelThatWouldBreakATable) {
  test::ScratchDir dir;
  const auto message = [&](const std::string& name, const std::string& text) {
    const std::string path = dir.write(name, text);
    return test::error_of([&] { read_run_manifest(path); });
  };
  // The same run under two spellings would count twice.
  const std::string twice =
      message("twice.csv", "file,fault_onset_s\na.csv,60\nb.csv,\n./a.csv,60\n");
  EXPECT_NE(twice.find(dir.path() + "/twice.csv:4: the run"), std::string::npos) << twice;
  EXPECT_NE(twice.find("listed twice (line 2)"), std::string::npos) << twice;
  const std::string control = message("control.csv", "file,fault_onset_s,fault\na.csv,60,l\x01\n");
  EXPECT_NE(control.find("control.csv:2: the fault label holds"), std::string::npos) << control;
}

}  // namespace
}  // namespace foresight
