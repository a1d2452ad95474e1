#include "foresight/io/shipped_files.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace foresight {
namespace {

/// DATADIR/foresight beside the library this function is in: LIBDIR/FORESIGHT_LIB_TO_DATA, the
/// same in the build tree (which links the source folders there) and once installed, wherever
/// the installed tree was put.
std::string data_beside_library() {
  static const std::string root = [] {
    Dl_info info{};
    if (::dladdr(reinterpret_cast<void*>(&data_beside_library), &info) == 0 ||
        info.dli_fname == nullptr)
      return std::string(".");
    const std::string library = info.dli_fname;
    const std::string::size_type slash = library.rfind('/');
    const std::string dir = slash == std::string::npos ? "." : library.substr(0, slash);
    return dir + "/" + FORESIGHT_LIB_TO_DATA;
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
