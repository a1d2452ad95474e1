// Fuzz target: URDF loading as robot and as arena. The input is the URDF text; the shipped
// meshes are copied beside it so that well-formed inputs reach the geometry checks.
#include <filesystem>

#include "foresight/model/arena.hpp"
#include "foresight/model/robot_model.hpp"
#include "foresight/model/scene.hpp"
#include "fuzz_support.hpp"
#include "io/shipped_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool meshes_copied = [] {
    namespace fs = std::filesystem;
    const fs::path dir = fs::path(foresight::fuzz::scratch_dir()) / "meshes";
    fs::create_directories(dir);
    for (const char* m : {"models/epuck/meshes/body.obj", "models/arena/meshes/wall_white.obj",
                          "models/arena/meshes/wall_grey.obj"})
      fs::copy_file(foresight::shipped_path(m), dir / fs::path(m).filename(),
                    fs::copy_options::overwrite_existing);
    return true;
  }();
  (void)meshes_copied;
  return foresight::fuzz::run_parser("model.urdf", data, size, [](const std::string& path) {
    try {
      (void)foresight::load_robot(path);
    } catch (const foresight::InputError&) {
    }
    (void)foresight::load_arena(path);
  });
}
