#include "io/file_checks.hpp"

#include <filesystem>
#include <fstream>
#include <system_error>

#include "foresight/core/error.hpp"

namespace foresight::io {

void require_non_empty_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError::in_file(path, "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (in && in.peek() == std::ifstream::traits_type::eof())
    throw InputError::in_file(path, "file is empty");
}

void require_final_line_break(const std::string& path, long last_line) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in || in.tellg() <= 0) return;
  in.seekg(-1, std::ios::end);
  char last = '\0';
  if (in.get(last) && last != '\n') {
    throw InputError::at_line(path, last_line,
                              "last row has no line break at its end: the file looks truncated");
  }
}

}  // namespace foresight::io
