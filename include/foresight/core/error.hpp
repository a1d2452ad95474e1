#pragma once
/// \file Errors that the command reports as bad input (exit status 2).
#include <stdexcept>
#include <string>

namespace foresight {

/// Bad input: a file, a setting or a command-line value that cannot be used. The message is one
/// line, `file:line: what is wrong` (or `file: ...` when there is no line, or just the problem
/// for a command-line value). Loading and validation throw it; the hot path never does.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}

  /// `file: what` — for a problem with a whole file.
  static InputError in_file(const std::string& file, const std::string& what) {
    return InputError(file + ": " + what);
  }
  /// `file:line: what` — for a problem at a known line (1-based).
  static InputError at_line(const std::string& file, long line, const std::string& what) {
    return InputError(file + ":" + std::to_string(line) + ": " + what);
  }
};

}  // namespace foresight
