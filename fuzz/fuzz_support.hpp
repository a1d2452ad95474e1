#pragma once
// Shared by the libFuzzer targets: every parser reads a file, so each input is written to a
// per-process scratch file first. A parser may throw foresight::InputError (bad input, the
// expected outcome); anything else escaping, a crash or a sanitizer report is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "foresight/core/error.hpp"

namespace foresight::fuzz {

/// A scratch directory of this process, created on first use.
inline const std::string& scratch_dir() {
  static const std::string dir = [] {
    const auto d =
        std::filesystem::temp_directory_path() / ("foresight-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d.string();
  }();
  return dir;
}

/// Writes the fuzzer's bytes to scratch_dir()/name and returns the path.
inline std::string write_input(const std::string& name, const std::uint8_t* data,
                               std::size_t size) {
  const std::string path = scratch_dir() + "/" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

/// Runs `parse(path)` on the input, accepting InputError as the answer to bad input.
template <typename Parse>
int run_parser(const std::string& name, const std::uint8_t* data, std::size_t size, Parse parse) {
  const std::string path = write_input(name, data, size);
  try {
    parse(path);
  } catch (const InputError&) {
  }
  return 0;
}

}  // namespace foresight::fuzz
