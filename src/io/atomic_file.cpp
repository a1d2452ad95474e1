#include "foresight/io/atomic_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "foresight/core/error.hpp"

namespace foresight {
namespace {

std::filesystem::path directory_of(const std::string& path) {
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  return dir.empty() ? std::filesystem::path(".") : dir;
}

}  // namespace

void require_writable(const std::string& path) {
  if (path.empty()) throw InputError("output path is empty");
  const std::filesystem::path dir = directory_of(path);
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError::in_file(path, "cannot write: directory " + dir.string() + " does not exist");
  if (std::filesystem::is_directory(path, ec))
    throw InputError::in_file(path, "cannot write: is a directory");
  if (::access(dir.c_str(), W_OK) != 0)
    throw InputError::in_file(path, "cannot write: directory " + dir.string() + " is not writable");
}

void write_file_atomically(const std::string& path, const std::string& content) {
  require_writable(path);
  std::string tmp =
      (directory_of(path) / ("." + std::filesystem::path(path).filename().string() + ".tmp.XXXXXX"))
          .string();
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) throw InputError::in_file(path, std::string("cannot write: ") + std::strerror(errno));
  bool ok = true;
  const char* data = content.data();
  std::size_t left = content.size();
  while (ok && left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ok = false;
      break;
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  ok = (::fsync(fd) == 0) && ok;
  ok = (::close(fd) == 0) && ok;
  if (ok) {
    ::chmod(tmp.c_str(), 0644);
    ok = std::rename(tmp.c_str(), path.c_str()) == 0;
  }
  if (!ok) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw InputError::in_file(path, "cannot write: " + why);
  }
}

}  // namespace foresight
