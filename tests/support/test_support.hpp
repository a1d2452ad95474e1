#pragma once
// Helpers shared by the tests: paths to the shipped sample data, a scratch directory, and a way
// to run the built `foresight` command and capture what it printed.
#include <string>

namespace foresight::test {

/// Absolute path of a file in the repository (e.g. "data/sample/ir_sweep.csv").
std::string repo_path(const std::string& relative);
/// Absolute path under ../shared, or "" when ../shared is absent (tests then GTEST_SKIP).
std::string shared_path(const std::string& relative);

/// A fresh empty directory, removed when the object dies.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  /// Writes `content` to file(name) and returns its path.
  std::string write(const std::string& name, const std::string& content) const;

 private:
  std::string path_;
};

struct CommandResult {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};
/// Runs the built foresight command with `args` (a shell-quoted argument string).
CommandResult run_foresight(const std::string& args);

/// Reads a whole file into a string ("" if it cannot be read).
std::string read_file(const std::string& path);

}  // namespace foresight::test
