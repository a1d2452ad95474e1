#pragma once
// Text read from a file, a pipe, a FIFO or standard input ("-"), line by line, with bounds: a
// line is at most kMaxLineBytes, a stream that is not a regular file gives at most
// kMaxStreamBytes, and a stream that sends nothing for the read timeout is refused instead of
// waited on for ever. A UTF-8 byte-order mark at the start is dropped. Followed (FollowInput),
// a stream has neither bound (it is live: its lines are read and let go), a regular file is
// read as it grows, and a last line without its line break is not given out (it may be half
// written). Internal to the library.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "foresight/io/follow.hpp"

namespace foresight::io {

class InputFile;

/// Longest line accepted, in bytes (a Motive export with a hundred bodies has lines of ~10 kB).
inline constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;
/// Most bytes read from a stream that is not a regular file (a pipe, a FIFO, a device): 1 GiB,
/// some 8 hours of a 120 Hz Motive export of one body.
inline constexpr std::uint64_t kMaxStreamBytes = std::uint64_t{1} << 30;
/// Seconds a stream may send nothing before it is refused; FORESIGHT_READ_TIMEOUT_S overrides.
inline constexpr double kDefaultReadTimeoutS = 10.0;

/// The name under which `path` appears in messages: "stdin" for "-", else the path.
std::string input_name(const std::string& path);

class TextInput {
 public:
  /// Opens `path` ("-": standard input) as InputFile does (a regular file or a stream). Throws
  /// InputError naming it when it cannot be opened, is a directory or a block device.
  explicit TextInput(const std::string& path, std::optional<FollowInput> follow = std::nullopt);
  ~TextInput();
  TextInput(const TextInput&) = delete;
  TextInput& operator=(const TextInput&) = delete;
  TextInput(TextInput&& other) noexcept;
  TextInput& operator=(TextInput&&) = delete;

  /// Reads the next line (without its line break) into `line`. False at the end. Throws
  /// InputError `name:line: ...` for a line over kMaxLineBytes (which, followed, is skipped: the
  /// next call reads the line after it), a read error, a stream over
  /// kMaxStreamBytes or one silent for longer than the read timeout.
  bool read_line(std::string& line);
  /// Up to `n` bytes ahead of what read_line() gave, without consuming them.
  std::string_view peek(std::size_t n);

  /// "stdin" or the path (for messages).
  const std::string& name() const { return name_; }
  /// 1-based number of the line read_line() gave last (0 before the first).
  long line() const { return line_; }
  /// Whether nothing at all was in the input (known once read_line() returned false).
  bool was_empty() const { return consumed_ == 0 && end_ && buffer_.empty(); }
  /// Whether the input ended with a line break (known once read_line() returned false).
  bool ended_with_line_break() const { return last_byte_ == '\n'; }
  /// Followed: the bytes of an unfinished last line that read_line() did not give out (0 when
  /// the input ended with a line break; known once read_line() returned false).
  std::size_t dropped_unfinished_bytes() const { return dropped_bytes_; }
  /// Fraction of a regular file's bytes consumed, in [0, 1]; 0 for a stream of unknown length.
  double fraction_read() const;

 private:
  bool fill();                  // reads more into buffer_; false at the end
  bool wait_for_growth();       // followed regular file at its end: false once quiet
  void skip_line();             // drops the bytes up to and with the next line break
  void drop_byte_order_mark();  // once, before the first line or peek

  std::string name_;
  std::unique_ptr<InputFile> file_;  // what fd_ is (io/input_file.hpp)
  int fd_ = -1;
  bool regular_ = false;
  bool end_ = false;
  std::uint64_t size_bytes_ = 0;
  std::uint64_t received_ = 0;  // bytes read from fd_
  std::uint64_t consumed_ = 0;  // bytes handed out as lines
  std::string buffer_;          // received, not yet consumed
  std::size_t start_ = 0;       // first unconsumed byte of buffer_
  char last_byte_ = '\0';
  long line_ = 0;
  bool at_start_ = true;  // a byte-order mark may still be dropped
  double timeout_s_ = kDefaultReadTimeoutS;
  std::optional<FollowInput> follow_;
  std::size_t dropped_bytes_ = 0;
};

}  // namespace foresight::io
