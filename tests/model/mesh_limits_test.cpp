// Hostile meshes: non-finite vertices, bad scales, files that are no regular files (a FIFO
// would block the reader for ever), too many files or bytes, deep COLLADA nesting.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <regex>
#include <string>
#include <thread>

#include "foresight/core/error.hpp"
#include "foresight/model/mesh.hpp"
#include "foresight/model/robot_model.hpp"
#include "io/shipped_files.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

std::string body_obj() { return test::read_file(shipped_path("models/epuck/meshes/body.obj")); }

/// The shipped e-puck in `dir` with its body mesh text `obj` (meshes/body.EXT) and one
/// substitution in the URDF.
std::string robot_with_mesh(const test::ScratchDir& dir, const std::string& obj,
                            const std::string& ext = "obj", const std::string& urdf_from = "",
                            const std::string& urdf_to = "") {
  std::string urdf = test::read_file(shipped_path("models/epuck/epuck.urdf"));
  urdf = std::regex_replace(urdf, std::regex("meshes/body\\.obj"), "meshes/body." + ext);
  if (!urdf_from.empty()) urdf = std::regex_replace(urdf, std::regex(urdf_from), urdf_to);
  std::filesystem::create_directories(dir.file("meshes"));
  dir.write("meshes/body." + ext, obj);
  return dir.write("robot.urdf", urdf);
}

/// `obj` with its first line starting with `prefix` replaced by `line`.
std::string with_first_line(std::string obj, const std::string& prefix, const std::string& line) {
  const std::size_t at = obj.find("\n" + prefix) + 1;
  return obj.replace(at, obj.find('\n', at) - at, line);
}

std::string mesh_error(const std::string& urdf) {
  return test::error_of([&] { (void)load_robot(urdf); });
}

TEST(MeshLimits, RefusesNonFiniteVertices) {
  for (const char* v : {"v nan 0 0.01", "v 0.01 inf 0", "v 0 0 1e999"}) {
    test::ScratchDir dir;
    const std::string urdf = robot_with_mesh(dir, with_first_line(body_obj(), "v ", v));
    const std::string m = mesh_error(urdf);
    EXPECT_NE(m.find(dir.file("meshes/body.obj") + ": a vertex is not finite"), std::string::npos)
        << v << ": " << m;
  }
}

TEST(MeshLimits, RefusesAScaleThatIsNotFiniteAndPositive) {
  for (const char* scale : {"0 1 1", "1 -1 1", "1 1 -0.001"}) {
    test::ScratchDir dir;
    const std::string urdf = robot_with_mesh(
        dir, body_obj(), "obj", "<mesh filename=\"meshes/body.obj\"/>",
        std::string("<mesh filename=\"meshes/body.obj\" scale=\"") + scale + "\"/>");
    test::expect_bad_input_refused(
        dir, "simulate --robot " + test::quoted(urdf) + " --pose 0,0,0 --duration 1",
        urdf + ": link 'base_link': mesh scale");
  }
  // urdfdom refuses "nan" itself; load_mesh checks its scale for any caller.
  const std::string obj = shipped_path("models/epuck/meshes/body.obj");
  for (const double bad : {double(NAN), double(INFINITY), 0.0, -1.0}) {
    EXPECT_NE(test::error_of([&] {
                (void)load_mesh(obj, {1.0, bad, 1.0});
              }).find("must be finite and positive"),
              std::string::npos)
        << bad;
  }
  // A huge scale gives vertices beyond any arena.
  EXPECT_NE(test::error_of([&] {
              (void)load_mesh(obj, {1e300, 1.0, 1.0});
            }).find("a vertex is farther than 1000 m"),
            std::string::npos);
}

TEST(MeshLimits, RefusesAMaterialLibraryThatIsAFifoWithoutWaiting) {
  // An OBJ whose mtllib names a FIFO: assimp's default file system blocks in fopen for ever.
  test::ScratchDir dir;
  const std::string urdf = robot_with_mesh(dir, "mtllib pipe.mtl\n" + body_obj());
  const std::string fifo = dir.file("meshes/pipe.mtl");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // A watchdog: should the loader block opening the FIFO, opening its write end lets it go on
  // (to an end of file) and the test fails instead of hanging.
  std::atomic<bool> done{false}, reader_waited{false};
  std::thread watchdog([&] {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!done && std::chrono::steady_clock::now() < until) {
      const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
      if (fd >= 0) {  // only succeeds with a reader waiting
        reader_waited = true;
        ::close(fd);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  const std::string m = mesh_error(urdf);
  done = true;
  watchdog.join();
  EXPECT_FALSE(reader_waited) << "the loader opened the FIFO and waited on it";
  EXPECT_NE(m.find(dir.file("meshes/body.obj") + ": cannot read mesh: '"), std::string::npos) << m;
  EXPECT_NE(m.find("pipe.mtl' is not a regular file"), std::string::npos) << m;
}

TEST(MeshLimits, RefusesADeviceBehindASymlink) {
  // /dev/zero never ends: a material library linked to it is refused, not read.
  test::ScratchDir dir;
  const std::string urdf = robot_with_mesh(dir, "mtllib zero.mtl\n" + body_obj());
  std::filesystem::create_symlink("/dev/zero", dir.file("meshes/zero.mtl"));
  EXPECT_NE(mesh_error(urdf).find("zero.mtl' is not a regular file"), std::string::npos);
}

TEST(MeshLimits, ReadsAnObjThatNamesItselfOnceButNotEndlessly) {
  test::ScratchDir once;
  const RobotModel r = load_robot(robot_with_mesh(once, "mtllib body.obj\n" + body_obj()));
  EXPECT_GT(r.body_mesh.triangles.size(), 100u);
  // Naming itself thousands of times re-read and re-parsed the whole file each time.
  test::ScratchDir many;
  std::string libs;
  for (int i = 0; i < 3000; ++i) libs += "mtllib body.obj\n";
  EXPECT_NE(mesh_error(robot_with_mesh(many, libs + body_obj())).find("opened once too often"),
            std::string::npos);
}

TEST(MeshLimits, RefusesAFaceIndexOutOfRange) {
  test::ScratchDir dir;
  const std::string urdf =
      robot_with_mesh(dir, with_first_line(body_obj(), "f ", "f 1 2 2000000000"));
  EXPECT_NE(mesh_error(urdf).find(dir.file("meshes/body.obj") + ": cannot read mesh"),
            std::string::npos);
}

TEST(MeshLimits, RefusesAMeshFileTooLargeBeforeReadingIt) {
  test::ScratchDir dir;
  const std::string urdf = robot_with_mesh(dir, "");
  // A sparse file: large, but written in no time.
  ASSERT_EQ(::truncate(dir.file("meshes/body.obj").c_str(), static_cast<off_t>(kMaxMeshBytes + 1)),
            0);
  EXPECT_NE(mesh_error(urdf).find("mesh file is larger than 32 MiB"), std::string::npos);
}

TEST(MeshLimits, RefusesFormatsItDoesNotRead) {
  test::ScratchDir dir;
  const std::string m =
      mesh_error(robot_with_mesh(dir, "ply\nformat ascii 1.0\nend_header\n", "ply"));
  EXPECT_NE(m.find("mesh format '.ply' is not supported"), std::string::npos) << m;
}

/// A COLLADA file with one triangle, instanced inside `depth` nested nodes.
std::string collada(int depth) {
  std::string nodes;
  for (int i = 0; i < depth; ++i) nodes += "<node id=\"n" + std::to_string(i) + "\">";
  nodes += "<instance_geometry url=\"#g\"/>";
  for (int i = 0; i < depth; ++i) nodes += "</node>";
  return "<?xml version=\"1.0\"?>\n"
         "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
         "<asset><unit meter=\"1\"/><up_axis>Z_UP</up_axis></asset>\n"
         "<library_geometries><geometry id=\"g\"><mesh>\n"
         "<source id=\"p\"><float_array id=\"pa\" count=\"9\">0 0 0 0.03 0 0.05 0 0.03 0.05"
         "</float_array><technique_common><accessor source=\"#pa\" count=\"3\" stride=\"3\">"
         "<param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
         "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>\n"
         "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>\n"
         "<triangles count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/>"
         "<p>0 1 2</p></triangles>\n</mesh></geometry></library_geometries>\n"
         "<library_visual_scenes><visual_scene id=\"s\">\n" +
         nodes +
         "\n</visual_scene></library_visual_scenes>\n"
         "<scene><instance_visual_scene url=\"#s\"/></scene></COLLADA>\n";
}

TEST(MeshLimits, RefusesDeeplyNestedColladaNodes) {
  // 100 000 nested nodes crashed assimp's recursive COLLADA reader (SIGSEGV).
  test::ScratchDir deep;
  const std::string mesh = deep.write("deep.dae", collada(100000));
  test::expect_input_error(
      [&] {
        (void)load_mesh(mesh, {1, 1, 1});
      },
      mesh, 10, "nested deeper than 256 levels");
  test::ScratchDir shallow;
  const TriangleMesh m = load_mesh(shallow.write("shallow.dae", collada(20)), {1, 1, 1});
  EXPECT_EQ(m.triangles.size(), 1u);
}

}  // namespace
}  // namespace foresight
