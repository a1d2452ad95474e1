#include "io/text_input.hpp"

#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "foresight/core/error.hpp"
#include "foresight/io/atomic_file.hpp"
#include "io/input_file.hpp"

namespace foresight::io {
namespace {

constexpr std::size_t kChunkBytes = 64 * 1024;
/// How often a followed input that has nothing new looks again (and at its stop flag).
constexpr int kFollowSliceMs = 20;
constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";

double read_timeout_s() {
  const char* env = std::getenv("FORESIGHT_READ_TIMEOUT_S");
  if (env == nullptr || *env == '\0') return kDefaultReadTimeoutS;
  char* end = nullptr;
  const double v = std::strtod(env, &end);
  if (end == env || *end != '\0' || !std::isfinite(v) || v <= 0.0)
    throw InputError("FORESIGHT_READ_TIMEOUT_S must be a positive number of seconds, got '" +
                     std::string(env) + "'");
  return v;
}

}  // namespace

std::string input_name(const std::string& path) { return path == "-" ? "stdin" : path; }

TextInput::TextInput(const std::string& path, std::optional<FollowInput> follow)
    : name_(input_name(path)), timeout_s_(read_timeout_s()), follow_(follow) {
  if (path.empty()) throw InputError("input path is empty");
  InputFile file = path == "-" ? InputFile::borrowed(STDIN_FILENO, name_)
                               : InputFile(path, Accept::file_or_stream);
  file_ = std::make_unique<InputFile>(std::move(file));
  fd_ = file_->fd();
  regular_ = file_->regular();
  if (regular_) {
    size_bytes_ = file_->size_bytes();
    note_input_descriptor(fd_);  // also standard input redirected from a file
  }
}

TextInput::~TextInput() = default;

TextInput::TextInput(TextInput&& o) noexcept
    : name_(std::move(o.name_)),
      file_(std::move(o.file_)),
      fd_(o.fd_),
      regular_(o.regular_),
      end_(o.end_),
      size_bytes_(o.size_bytes_),
      received_(o.received_),
      consumed_(o.consumed_),
      buffer_(std::move(o.buffer_)),
      start_(o.start_),
      last_byte_(o.last_byte_),
      line_(o.line_),
      at_start_(o.at_start_),
      timeout_s_(o.timeout_s_),
      follow_(o.follow_),
      dropped_bytes_(o.dropped_bytes_) {
  o.fd_ = -1;
}

bool TextInput::fill() {
  if (end_) return false;
  if (start_ > 0 && start_ >= buffer_.size() / 2) {
    buffer_.erase(0, start_);
    start_ = 0;
  }
  const auto stopped = [&] {
    return follow_ && follow_->stop != nullptr && follow_->stop->load(std::memory_order_relaxed);
  };
  for (;;) {
    if (stopped()) {
      end_ = true;
      return false;
    }
    if (!regular_) {
      // Wait for data (or the writer's end): followed, for ever, a slice at a time; else at
      // most the read timeout.
      pollfd p{fd_, POLLIN, 0};
      const int ms =
          follow_ ? kFollowSliceMs : static_cast<int>(std::min(timeout_s_ * 1000.0, 2.0e9));
      const int rc = ::poll(&p, 1, ms);
      if (rc < 0 && errno == EINTR) continue;
      if (rc == 0 && follow_) continue;
      if (rc == 0)
        throw InputError::at_line(
            name_, line_ + 1,
            "no data for " + number_text(timeout_s_) + " s (a pipe or FIFO nobody writes to?)");
    }
    const std::size_t old = buffer_.size();
    buffer_.resize(old + kChunkBytes);
    const ssize_t n = ::read(fd_, buffer_.data() + old, kChunkBytes);
    if (n < 0) {
      buffer_.resize(old);
      if (errno == EINTR || errno == EAGAIN) continue;
      throw InputError::at_line(name_, line_ + 1,
                                std::string("read error: ") + std::strerror(errno));
    }
    buffer_.resize(old + static_cast<std::size_t>(n));
    if (n == 0) {
      if (follow_ && regular_ && wait_for_growth()) continue;
      end_ = true;
      return false;
    }
    received_ += static_cast<std::uint64_t>(n);
    last_byte_ = buffer_.back();
    if (!regular_ && !follow_ && received_ > kMaxStreamBytes) {
      throw InputError::at_line(name_, line_ + 1,
                                "more than " + std::to_string(kMaxStreamBytes >> 20) +
                                    " MiB from a stream that is not a regular file");
    }
    return true;
  }
}

bool TextInput::wait_for_growth() {
  // The quiet time counts from each time the end is reached.
  const auto quiet_until =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(follow_->quiet_s);
  while (std::chrono::steady_clock::now() < quiet_until) {
    if (follow_->stop != nullptr && follow_->stop->load(std::memory_order_relaxed)) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(kFollowSliceMs));
    struct stat st {};
    if (::fstat(fd_, &st) != 0) return false;
    // Grown: read on. Shorter than what was read: truncated or replaced, which ends the run.
    const auto size = static_cast<std::uint64_t>(st.st_size);
    if (size > received_) return true;
    if (size < received_) return false;
  }
  return false;
}

void TextInput::drop_byte_order_mark() {
  if (!at_start_) return;
  at_start_ = false;
  while (buffer_.size() - start_ < kByteOrderMark.size() && fill()) {
  }
  if (std::string_view(buffer_).substr(start_, kByteOrderMark.size()) == kByteOrderMark) {
    start_ += kByteOrderMark.size();
    consumed_ += kByteOrderMark.size();
  }
}

std::string_view TextInput::peek(std::size_t n) {
  drop_byte_order_mark();
  while (buffer_.size() - start_ < n && fill()) {
  }
  return std::string_view(buffer_).substr(start_, std::min(n, buffer_.size() - start_));
}

void TextInput::skip_line() {
  for (;;) {
    const std::size_t nl = buffer_.find('\n', start_);
    const std::size_t end = nl == std::string::npos ? buffer_.size() : nl + 1;
    consumed_ += end - start_;
    start_ = end;
    if (nl != std::string::npos || !fill()) break;
  }
  ++line_;
}

bool TextInput::read_line(std::string& line) {
  drop_byte_order_mark();
  std::size_t searched = start_;
  for (;;) {
    const std::size_t nl = buffer_.find('\n', searched);
    if ((nl == std::string::npos ? buffer_.size() : nl) - start_ > kMaxLineBytes) {
      const long overlong = line_ + 1;
      if (follow_) skip_line();  // a live stream reads on after it: it reads the next line
      throw InputError::at_line(
          name_, overlong,
          "line longer than " + std::to_string(kMaxLineBytes >> 20) + " MiB: not a text export");
    }
    if (nl != std::string::npos) {
      line.assign(buffer_, start_, nl - start_);
      consumed_ += nl + 1 - start_;
      start_ = nl + 1;
      ++line_;
      return true;
    }
    searched = buffer_.size();
    const std::size_t before = start_;
    if (!fill()) break;
    searched -= before - start_;  // fill() may have moved the unconsumed bytes to the front
  }
  if (start_ >= buffer_.size()) return false;
  if (follow_) {  // followed, an unfinished last line may be half written: it is not given out
    dropped_bytes_ = buffer_.size() - start_;
    start_ = buffer_.size();
    return false;
  }
  line.assign(buffer_, start_, std::string::npos);  // a last line without its line break
  consumed_ += buffer_.size() - start_;
  start_ = buffer_.size();
  ++line_;
  return true;
}

double TextInput::fraction_read() const {
  if (!regular_ || size_bytes_ == 0 || follow_) return 0.0;
  return std::min(1.0, double(consumed_) / double(size_bytes_));
}

}  // namespace foresight::io
