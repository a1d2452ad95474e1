#include "io/shipped_files.hpp"

#include <dlfcn.h>
#include <link.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace foresight {
namespace {

/// The file that holds this code: the shared library, or the program or Python module that the
/// internal library is linked into (the main program's link map has no name: /proc/self/exe).
std::filesystem::path binary_of_this_code() {
  Dl_info info{};
  link_map* map = nullptr;
  if (::dladdr1(reinterpret_cast<void*>(&binary_of_this_code), &info,
                reinterpret_cast<void**>(&map), RTLD_DL_LINKMAP) == 0 ||
      map == nullptr)
    return {};
  if (map->l_name != nullptr && *map->l_name != '\0') return map->l_name;
  std::error_code ec;
  return std::filesystem::read_symlink("/proc/self/exe", ec);
}

/// FORESIGHT_DATA_DIR (DATADIR/foresight) in the nearest folder above the file that holds this
/// code: PREFIX/share/foresight for PREFIX/lib/libforesight.so, PREFIX/bin/foresight and
/// PREFIX/lib/python3/dist-packages/foresight.*.so alike; build/share/foresight (which links
/// the source folders) for the build tree's library, command, module and tests. Found once.
std::string data_beside_library() {
  static const std::string root = [] {
    const std::filesystem::path binary = binary_of_this_code();
    std::filesystem::path dir = binary.empty() ? std::filesystem::path(".") : binary.parent_path();
    for (std::filesystem::path up = dir; !up.empty(); up = up.parent_path()) {
      std::error_code ec;
      if (std::filesystem::is_directory(up / FORESIGHT_DATA_DIR, ec))
        return (up / FORESIGHT_DATA_DIR).string();
      if (up == up.parent_path()) break;
    }
    return (dir / ".." / FORESIGHT_DATA_DIR).string();  // where it would be: for messages
  }();
  return root;
}

}  // namespace

std::string shipped_path(const std::string& relative) {
  const char* home = std::getenv("FORESIGHT_HOME");
  if (home != nullptr && *home != '\0') return std::string(home) + "/" + relative;
  // Without the links and "..": the file's own path (in the build tree, the source folder's).
  std::error_code ec;
  const std::filesystem::path p =
      std::filesystem::weakly_canonical(data_beside_library() + "/" + relative, ec);
  if (ec) return data_beside_library() + "/" + relative;
  const bool folder = !relative.empty() && relative.back() == '/';  // kept as it was asked
  return folder ? p.string() + "/" : p.string();
}

std::string default_robot_urdf() { return shipped_path("models/epuck/epuck.urdf"); }
std::string default_arena_urdf() { return shipped_path("models/arena/arena.urdf"); }
std::string default_calibration_yaml() { return shipped_path("calibration/epuck.yaml"); }

std::string or_shipped(const std::string& path, std::string (*fallback)()) {
  return path.empty() ? fallback() : path;
}

}  // namespace foresight
