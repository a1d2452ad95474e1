#pragma once
// Line-by-line CSV reading for every importer: quoted fields, CRLF, line numbers for messages,
// and strict number parsing (no NaN text, no trailing garbage). Internal to the library.
#include <string>
#include <string_view>
#include <vector>

#include "io/text_input.hpp"

namespace foresight::io {

/// Reads a CSV file, a pipe or standard input ("-") one record at a time (see TextInput for the
/// bounds). An input that cannot be opened, is a directory, is empty or holds NUL bytes
/// (binary) throws InputError naming it.
class CsvReader {
 public:
  explicit CsvReader(const std::string& path, std::optional<FollowInput> follow = std::nullopt);

  /// Reads the next line into `fields` (unquoted). Returns false at end of file. Blank lines are
  /// returned as a single empty field.
  bool next(std::vector<std::string>& fields);
  /// Up to `n` bytes of what next() reads next, without consuming them.
  std::string_view peek(std::size_t n) { return in_.peek(n); }

  /// 1-based number of the line last returned by next().
  long line() const { return in_.line(); }
  /// The input's name in messages ("stdin" for "-").
  const std::string& path() const { return in_.name(); }
  /// Fraction of the file's bytes read so far, in [0, 1] (for progress reports).
  double fraction_read() const { return in_.fraction_read(); }
  /// Throws InputError `file:line: ...` when the input, read to its end, did not end with a line
  /// break: a machine export always ends its last row with one, so its absence means the file
  /// was cut short.
  void require_final_line_break() const;
  /// Followed: the bytes of an unfinished last line that were not given out (TextInput).
  std::size_t dropped_unfinished_bytes() const { return in_.dropped_unfinished_bytes(); }

  /// Parses a finite number from `field`; throws InputError `path:line: <what> ...` otherwise.
  double number(const std::string& field, const std::string& what) const;
  /// Parses an integer from `field`; throws InputError otherwise.
  long integer(const std::string& field, const std::string& what) const;

 private:
  TextInput in_;
  std::string buffer_;
};

/// Splits one CSV line into fields, removing surrounding quotes and undoubling "" inside them.
void split_csv_line(std::string_view line, std::vector<std::string>& fields);

/// `text` without leading and trailing blanks (spaces, tabs, carriage returns).
std::string trimmed(std::string_view text);

/// Whether `fields` (as CsvReader::next gives them) is a blank line: one field, all blanks.
bool is_blank_line(const std::vector<std::string>& fields);

/// The fields joined by commas (a header line as it reads, for messages).
std::string joined(const std::vector<std::string>& fields);

/// Parses a finite double; false when `text` is empty, not a number, NaN/inf or has trailing
/// characters (surrounding spaces are allowed).
bool parse_finite(std::string_view text, double& value);

}  // namespace foresight::io
