#include "cli/plotting.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>

#include "foresight/core/error.hpp"

extern char** environ;

namespace foresight::cli {

int run_program(const std::vector<std::string>& args, bool quiet) {
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  } else {
    posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  }
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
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
