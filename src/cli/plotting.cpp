#include "cli/plotting.hpp"

#include <cstdlib>

#include "foresight/core/error.hpp"
#include "io/interrupt_cleanup.hpp"

namespace foresight::cli {

int run_program(const std::vector<std::string>& args, bool quiet) {
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  return run_child(argv.data(), quiet);
}

std::string plotting_python() {
  static std::string chosen;
  if (!chosen.empty()) return chosen;
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("FORESIGHT_PYTHON"); env != nullptr && *env != '\0') {
    candidates.push_back(env);
  } else {
    candidates = {"/usr/bin/python3", "python3"};
  }
  bool found = false;
  for (const std::string& python : candidates) {
    const int rc = run_program({python, "-c", "import matplotlib"}, true);
    if (rc == 0) return chosen = python;
    found = found || rc != -1;
  }
  throw InputError(
      std::string("needs python3 with matplotlib (Debian package python3-matplotlib)") +
      (found ? ": matplotlib does not import" : ": python3 not found"));
}

}  // namespace foresight::cli
