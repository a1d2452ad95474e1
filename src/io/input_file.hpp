#pragma once
// Opening a file to read: the one way the library opens what it reads. It opens without
// blocking (a FIFO nobody writes to does not wait for a writer) and refuses what is not a
// regular file, or, where a stream is allowed, a regular file or a pipe, FIFO or character
// device; read whole, the content is bounded. Internal to the library.
#include <cstdint>
#include <optional>
#include <string>

namespace foresight::io {

/// What a reader accepts.
enum class Accept {
  regular_file,    ///< a regular file only (what is read whole, seeked or cached)
  file_or_stream,  ///< also a pipe, FIFO, socket or character device (a stream read line by line)
};

/// An open file to read, closed when destroyed.
class InputFile {
 public:
  /// Opens `path`; throws InputError naming it (InputError::in_file) when it is missing
  /// ("file not found"), cannot be opened, is a directory, or is not what `accept` allows. A
  /// regular file is recorded as an input of the run (note_input: no output may replace it).
  InputFile(const std::string& path, Accept accept);
  /// The same, none instead of the error (for a cache: what cannot be read is not used), the
  /// problem in `problem` when given; not recorded as an input (it may be an output to replace).
  static std::optional<InputFile> try_open(const std::string& path, Accept accept,
                                           std::string* problem = nullptr);
  /// Wraps an open descriptor (not owned: standard input).
  static InputFile borrowed(int fd, const std::string& name);
  ~InputFile();
  InputFile(InputFile&& other) noexcept;
  InputFile& operator=(InputFile&&) = delete;
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  int fd() const { return fd_; }
  bool regular() const { return regular_; }
  /// The size of a regular file when opened, in bytes (0 for a stream).
  std::uint64_t size_bytes() const { return size_bytes_; }
  /// Reads a regular file to its end into `bytes` (appended), stopping once more than
  /// `max_bytes` are read (at most one 64 KiB chunk more: a file that grows while it is read is
  /// seen to be too long). "" or what went wrong.
  std::string read_to_end(std::string& bytes, std::uint64_t max_bytes);

 private:
  InputFile() = default;
  /// "" when `path` opened as `accept` allows, else the problem (the file closed).
  std::string open(const std::string& path, Accept accept);

  int fd_ = -1;
  bool owns_ = false;
  bool regular_ = false;
  std::uint64_t size_bytes_ = 0;
};

/// The bytes of the regular file `path`, read whole. Throws InputError naming it for what
/// InputFile refuses, a read error, or more than `max_bytes` ("larger than N MiB (`limit`)",
/// `limit` saying whose bound it is, as "the most a URDF may hold").
std::string read_whole_file(const std::string& path, std::uint64_t max_bytes,
                            const std::string& limit);

}  // namespace foresight::io
