#pragma once
/// \file Errors that say what in the input is bad: a file, a line, or a named field.
#include <stdexcept>
#include <string>
#include <utility>

namespace foresight {

/// `v` as a message shows it: the shortest of the default stream format ("0.1", "1e-06").
std::string number_text(double v);

/// `text` with each control character (bytes below 0x20, and 0x7f) written as `\xHH`: what a
/// message may quote of an input and still be one line that a terminal shows as it reads (an
/// escape sequence in a name or a field is shown, not obeyed).
std::string printable_text(const std::string& text);

/// Whether `text` holds a control character (what printable_text escapes).
bool has_control_character(const std::string& text);

/// Bad input: a file, a setting or a value that cannot be used. The message is one line,
/// `file:line: what is wrong` (or `file: ...` when there is no line), its control characters
/// escaped (printable_text), whatever of the input it quotes. Loading and validation throw it;
/// the hot path never does.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(printable_text(message)) {}

  /// `file: what` — for a problem with a whole file.
  static InputError in_file(const std::string& file, const std::string& what) {
    return InputError(file + ": " + what);
  }
  /// `file:line: what` — for a problem at a known line (1-based).
  static InputError at_line(const std::string& file, long line, const std::string& what) {
    return InputError(file + ":" + std::to_string(line) + ": " + what);
  }
};

/// A bad value of a named field of a settings value (the field's name carries its unit):
/// `horizon_s must be in (0, 3600] s`. A front end that sets the field from something the user
/// typed (a command-line flag, a Python argument) can name that instead, with problem().
class FieldError : public InputError {
 public:
  FieldError(std::string field, std::string problem)
      : InputError(field + " " + problem),
        field_(printable_text(field)),
        problem_(printable_text(problem)) {}

  /// The field, e.g. "horizon_s".
  const std::string& field() const { return field_; }
  /// What is wrong with it, e.g. "must be in (0, 3600] s".
  const std::string& problem() const { return problem_; }

 private:
  std::string field_;
  std::string problem_;
};

}  // namespace foresight
