#include "io/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "foresight/core/error.hpp"
#include "foresight/io/atomic_file.hpp"

namespace foresight::io {

std::string InputFile::open(const std::string& path, Accept accept) {
  if (path.empty()) return "input path is empty";
  // Non-blocking, so that opening a FIFO nobody writes to does not wait for a writer.
  fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd_ < 0) {
    if (errno == ENOENT || errno == ENOTDIR) return "file not found";
    return std::string("cannot open file: ") + std::strerror(errno);
  }
  owns_ = true;
  struct stat st {};
  std::string problem;
  if (::fstat(fd_, &st) != 0) {
    problem = std::string("cannot read: ") + std::strerror(errno);
  } else if (S_ISDIR(st.st_mode)) {
    problem = "is a directory, not a file";
  } else if (S_ISREG(st.st_mode)) {
    regular_ = true;
    size_bytes_ = static_cast<std::uint64_t>(st.st_size);
  } else if (accept == Accept::regular_file || S_ISBLK(st.st_mode)) {
    problem = "is not a regular file (a FIFO, device or socket)";
  }
  if (!problem.empty()) {
    ::close(fd_);
    fd_ = -1;
    owns_ = false;
  }
  return problem;
}

InputFile::InputFile(const std::string& path, Accept accept) {
  const std::string problem = open(path, accept);
  if (!problem.empty()) throw InputError::in_file(path.empty() ? "input" : path, problem);
  if (regular_) note_input_descriptor(fd_);  // an output onto it is then refused
}

std::optional<InputFile> InputFile::try_open(const std::string& path, Accept accept,
                                             std::string* problem) {
  InputFile f;
  std::string why = f.open(path, accept);
  if (why.empty()) return f;
  if (problem != nullptr) *problem = std::move(why);
  return std::nullopt;
}

InputFile InputFile::borrowed(int fd, const std::string& name) {
  InputFile f;
  f.fd_ = fd;
  struct stat st {};
  if (::fstat(fd, &st) != 0)
    throw InputError::in_file(name, "cannot read: " + std::string(std::strerror(errno)));
  if (S_ISDIR(st.st_mode)) throw InputError::in_file(name, "is a directory, not a file");
  f.regular_ = S_ISREG(st.st_mode);
  f.size_bytes_ = f.regular_ ? static_cast<std::uint64_t>(st.st_size) : 0;
  return f;
}

InputFile::~InputFile() {
  if (owns_ && fd_ >= 0) ::close(fd_);
}

InputFile::InputFile(InputFile&& o) noexcept
    : fd_(o.fd_), owns_(o.owns_), regular_(o.regular_), size_bytes_(o.size_bytes_) {
  o.fd_ = -1;
  o.owns_ = false;
}

std::string InputFile::read_to_end(std::string& bytes, std::uint64_t max_bytes) {
  const std::size_t start = bytes.size();
  char chunk[1 << 16];
  for (;;) {
    if (bytes.size() - start > max_bytes) return "";  // the caller sees it is too long
    const ssize_t n = ::read(fd_, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return std::string("cannot read: ") + std::strerror(errno);
    if (n == 0) return "";
    bytes.append(chunk, static_cast<std::size_t>(n));
  }
}

std::string read_whole_file(const std::string& path, std::uint64_t max_bytes,
                            const std::string& limit) {
  InputFile in(path, Accept::regular_file);
  const auto too_big = [&] {
    return InputError::in_file(
        path, "file is larger than " + std::to_string(max_bytes >> 20) + " MiB (" + limit + ")");
  };
  if (in.size_bytes() > max_bytes) throw too_big();
  std::string bytes;
  const std::string problem = in.read_to_end(bytes, max_bytes);
  if (!problem.empty()) throw InputError::in_file(path, problem);
  if (bytes.size() > max_bytes) throw too_big();
  return bytes;
}

}  // namespace foresight::io
