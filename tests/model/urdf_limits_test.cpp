// Bounds on a URDF's size, nesting and counts, checked before urdfdom's recursive XML parser
// sees the text; byte order marks and CRLF line ends pass.
#include "model/urdf_limits.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "foresight/core/error.hpp"
#include "foresight/model/robot_model.hpp"
#include "io/shipped_files.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

/// The shipped e-puck URDF with `insert` put just inside <robot>, in `dir` beside its mesh.
std::string epuck_with(const test::ScratchDir& dir, const std::string& insert,
                       const std::string& name = "robot.urdf") {
  std::string text = test::read_file(shipped_path("models/epuck/epuck.urdf"));
  const std::string robot = "<robot name=\"epuck\">";
  text.replace(text.find(robot), robot.size(), robot + insert);
  std::filesystem::create_directories(dir.file("meshes"));
  dir.write("meshes/body.obj", test::read_file(shipped_path("models/epuck/meshes/body.obj")));
  return dir.write(name, text);
}

std::string repeated(const std::string& s, std::size_t n) {
  std::string out;
  out.reserve(s.size() * n);
  for (std::size_t i = 0; i < n; ++i) out += s;
  return out;
}

/// The refusal of the `simulate` command for `urdf`: exit 2, one line naming it, no output.
void expect_simulate_refuses(const test::ScratchDir& dir, const std::string& urdf,
                             const std::string& fragment) {
  test::expect_bad_input_refused(
      dir, "simulate --robot " + test::quoted(urdf) + " --pose 0,0,0 --duration 1", fragment);
}

TEST(UrdfLimits, RefusesDeepNestingNamingFileAndLine) {
  // 100 000 nested elements overflowed TinyXML's recursion (SIGSEGV); one a line, the 65th
  // level (line 65: <robot> is line 1) is the first refused.
  test::ScratchDir dir;
  const std::string urdf =
      dir.write("deep.urdf", "<robot name=\"x\">\n" + repeated("<a>\n", 100000) +
                                 repeated("</a>", 100000) + "</robot>\n");
  test::expect_input_error([&] { (void)load_robot(urdf); }, urdf, 65,
                           "nested deeper than 64 levels");
  expect_simulate_refuses(dir, urdf, urdf + ":65: elements nested deeper than 64 levels");
}

TEST(UrdfLimits, CountsOnlyRealElements) {
  // Tags inside comments, CDATA, processing instructions and quoted attribute values are no
  // elements, and self-closing ones do not nest: the robot still loads.
  test::ScratchDir dir;
  const std::string hidden = repeated("<a><b>", 200);
  const std::string insert = "\n<!-- " + hidden + " -->\n<![CDATA[" + hidden + "]]>\n<?pi " +
                             repeated("<a", 200) + "?>\n<nothing note=\"" + hidden + "\" n2='" +
                             hidden + "'/>\n" + repeated("<empty/>\n", 500);
  const RobotModel r = load_robot(epuck_with(dir, insert));
  EXPECT_NEAR(r.wheel_radius_m, 0.0205, 1e-12);
}

TEST(UrdfLimits, AcceptsTheDeepestNestingAllowed) {
  const auto nested = [](int levels) {
    return repeated("<a x='>'>", static_cast<std::size_t>(levels)) +
           repeated("</a>", static_cast<std::size_t>(levels));
  };
  EXPECT_NO_THROW(urdf_document::check_urdf_limits("n.urdf", nested(urdf_document::kMaxUrdfDepth)));
  test::expect_input_error(
      [&] { urdf_document::check_urdf_limits("n.urdf", nested(urdf_document::kMaxUrdfDepth + 1)); },
      "n.urdf", 1, "nested deeper than 64 levels");
}

TEST(UrdfLimits, RefusesTooManyLinksNamingTheLine) {
  // 100 000 links in a chain took more than a minute to load.
  test::ScratchDir dir;
  std::string links;
  for (long i = 0; i <= urdf_document::kMaxUrdfLinks; ++i)
    links += "<link name=\"extra" + std::to_string(i) + "\"/>\n";
  const std::string urdf = epuck_with(dir, "\n" + links);
  // The shipped robot's 11 links come after the insert: the extra link over the limit is on
  // line 7 + 2000 (the insert starts on line 7, after the comment and <robot>).
  const long line = 6 + 1 + urdf_document::kMaxUrdfLinks;
  test::expect_input_error([&] { (void)load_robot(urdf); }, urdf, line,
                           "more than 2000 <link> elements");
}

TEST(UrdfLimits, LoadsAChainOfManyLinksInBounds) {
  // A chain of fixed joints just under the limits: no stack overflow walking it.
  test::ScratchDir dir;
  std::string chain =
      "<joint name=\"j_base\" type=\"fixed\"><parent link=\"base_link\"/>"
      "<child link=\"c0\"/></joint>\n";
  const int n = static_cast<int>(urdf_document::kMaxUrdfLinks) - 20;
  for (int i = 0; i < n; ++i) {
    chain += "<link name=\"c" + std::to_string(i) + "\"/>";
    if (i + 1 < n) {
      chain += "<joint name=\"j" + std::to_string(i) + "\" type=\"fixed\"><parent link=\"c" +
               std::to_string(i) + "\"/><child link=\"c" + std::to_string(i + 1) + "\"/></joint>";
    }
    chain += "\n";
  }
  const RobotModel r = load_robot(epuck_with(dir, "\n" + chain));
  EXPECT_NEAR(r.wheel_separation_m, 0.053, 1e-12);
}

TEST(UrdfLimits, RefusesAnElementWithTooManyAttributes) {
  // 100 000 attributes on <robot> took TinyXML minutes (each new one is compared with all).
  test::ScratchDir dir;
  std::string attributes;
  for (int i = 0; i < 100000; ++i) attributes += " a" + std::to_string(i) + "=\"1\"";
  std::string text = test::read_file(shipped_path("models/epuck/epuck.urdf"));
  text.replace(text.find("<robot name=\"epuck\""), 19, "<robot name=\"epuck\"" + attributes);
  const std::string urdf = dir.write("attributes.urdf", text);
  expect_simulate_refuses(dir, urdf, urdf + ":6: an element with more than 64 attributes");
}

TEST(UrdfLimits, RefusesAFileTooLarge) {
  test::ScratchDir dir;
  // A valid start and a comment that makes the file one byte too long.
  const std::string head = "<robot name=\"x\"><!--";
  std::string text = head + std::string(urdf_document::kMaxUrdfBytes + 1 - head.size() - 12, ' ') +
                     "--></robot>\n";
  ASSERT_EQ(text.size(), urdf_document::kMaxUrdfBytes + 1);
  const std::string urdf = dir.write("large.urdf", text);
  expect_simulate_refuses(dir, urdf, urdf + ": file is larger than 16 MiB");
}

TEST(UrdfLimits, RefusesEntityDeclarations) {
  // TinyXML does not expand entities (no "billion laughs"), but such a file is no URDF.
  test::ScratchDir dir;
  const std::string entities =
      "<?xml version=\"1.0\"?>\n<!DOCTYPE robot [\n<!ENTITY a \"aaaaaaaaaa\">\n"
      "<!ENTITY b \"&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;\">\n]>\n<robot name=\"x\">&b;</robot>\n";
  const std::string urdf = dir.write("entities.urdf", entities);
  expect_simulate_refuses(dir, urdf, urdf + ":2: a document type declaration");
}

TEST(UrdfLimits, AcceptsAByteOrderMarkAndCrlfLineEnds) {
  test::ScratchDir dir;
  std::string text = test::read_file(shipped_path("models/epuck/epuck.urdf"));
  std::string crlf = "\xEF\xBB\xBF";
  for (const char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  std::filesystem::create_directories(dir.file("meshes"));
  dir.write("meshes/body.obj", test::read_file(shipped_path("models/epuck/meshes/body.obj")));
  const RobotModel r = load_robot(dir.write("crlf.urdf", crlf));
  const RobotModel shipped = load_robot(shipped_path("models/epuck/epuck.urdf"));
  EXPECT_EQ(r.wheel_radius_m, shipped.wheel_radius_m);
  EXPECT_EQ(r.wheel_separation_m, shipped.wheel_separation_m);
  EXPECT_EQ(r.body_radius_m, shipped.body_radius_m);
  for (int i = 0; i < kIrSensorCount; ++i)
    EXPECT_EQ(r.ir[i].heading_rad, shipped.ir[i].heading_rad);
  // A refusal in such a file still names the right line.
  const std::string deep =
      "\xEF\xBB\xBF<robot name=\"x\">\r\n" + repeated("<a>\r\n", 100) + "</robot>";
  test::expect_input_error([&] { urdf_document::check_urdf_limits("crlf.urdf", deep); },
                           "crlf.urdf", 65, "nested deeper");
}

}  // namespace
}  // namespace foresight
