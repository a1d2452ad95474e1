#include "foresight/io/interrupt_cleanup.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>
#include <utility>

extern char** environ;

namespace foresight {
namespace {

struct Registry {
  std::recursive_mutex mutex;  // recursive: placing outputs forgets their temporaries
  std::set<std::string> temporaries;
  std::set<pid_t> children;
  bool finishing = false;  // outputs are in place: interrupts no longer end the process
  int pending = 0;         // the signal that came while finishing (resume_interrupts)
};

/// The flag stop_on_interrupt registered, or nullptr.
std::atomic<std::atomic<bool>*> graceful_stop{nullptr};

Registry& registry() {
  static Registry* r = new Registry();  // never destroyed: the signal thread may outlive main
  return *r;
}

/// SIGINT, SIGTERM and SIGHUP, but those the process was started with ignored (as a shell
/// starts a background job with SIGINT ignored): those stay ignored.
const sigset_t& handled_signals() {
  static const sigset_t set = [] {
    sigset_t s;
    sigemptyset(&s);
    for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction now {};
      if (::sigaction(sig, nullptr, &now) == 0 && now.sa_handler == SIG_IGN) continue;
      sigaddset(&s, sig);
    }
    return s;
  }();
  return set;
}

/// Stops the children (SIGTERM, then SIGKILL after a second) and removes the temporaries.
void clean_up(Registry& r) {
  for (const pid_t pid : r.children) ::kill(pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  for (const pid_t pid : r.children) {
    int status = 0;
    while (::waitpid(pid, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > deadline) {
        ::kill(pid, SIGKILL);
        ::waitpid(pid, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  for (const std::string& path : r.temporaries) {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
}

void wait_for_signals() {
  const sigset_t& set = handled_signals();
  int sig = 0;
  for (;;) {
    while (sigwait(&set, &sig) != 0) {
    }
    std::atomic<bool>* stop = graceful_stop.load();
    if (stop != nullptr && !stop->exchange(true)) continue;  // a live run ends its input
    registry().mutex.lock();  // held until the end: nothing new is created meanwhile
    if (!registry().finishing) break;
    registry().pending = sig;
    registry().mutex.unlock();  // the outputs are in place: the run ends normally
  }
  Registry& r = registry();
  clean_up(r);
  // End the process by the signal itself, as an uncaught signal would.
  ::signal(sig, SIG_DFL);
  sigset_t one;
  sigemptyset(&one);
  sigaddset(&one, sig);
  pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
  ::raise(sig);
  std::_Exit(128 + sig);
}

}  // namespace

void install_interrupt_cleanup() {
  static std::once_flag once;
  std::call_once(once, [] {
    ::signal(SIGXFSZ, SIG_IGN);
    pthread_sigmask(SIG_BLOCK, &handled_signals(), nullptr);
    std::thread(wait_for_signals).detach();
  });
}

void stop_on_interrupt(std::atomic<bool>* flag) { graceful_stop.store(flag); }

void place_outputs(const std::vector<std::string>& targets, const std::function<void()>& place) {
  Registry& r = registry();
  const std::lock_guard<std::recursive_mutex> lock(r.mutex);
  bool user_folders = false;
  for (const std::string& t : targets) {
    bool inside = false;
    for (const std::string& tmp : r.temporaries) {
      inside = inside || (t.size() > tmp.size() && t.compare(0, tmp.size(), tmp) == 0 &&
                          t[tmp.size()] == '/');
    }
    user_folders = user_folders || !inside;
  }
  place();
  if (user_folders) r.finishing = true;
}

void resume_interrupts() {
  Registry& r = registry();
  int pending = 0;
  {
    const std::lock_guard<std::recursive_mutex> lock(r.mutex);
    r.finishing = false;
    pending = std::exchange(r.pending, 0);
  }
  if (pending == 0) return;
  ::kill(::getpid(), pending);  // to the thread that waits for it: it ends the process
  for (;;) ::pause();           // (this thread blocks the signal)
}

int create_temporary_file(std::string& pattern) {
  Registry& r = registry();
  const std::lock_guard<std::recursive_mutex> lock(r.mutex);
  const int fd = ::mkstemp(pattern.data());
  if (fd >= 0) r.temporaries.insert(pattern);
  return fd;
}

bool create_temporary_directory(std::string& pattern) {
  Registry& r = registry();
  const std::lock_guard<std::recursive_mutex> lock(r.mutex);
  if (::mkdtemp(pattern.data()) == nullptr) return false;
  r.temporaries.insert(pattern);
  return true;
}

void forget_temporary(const std::string& path) {
  Registry& r = registry();
  const std::lock_guard<std::recursive_mutex> lock(r.mutex);
  r.temporaries.erase(path);
}

int run_child(char* const* argv, bool quiet) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  } else {
    posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  }
  // The child starts with no signal blocked (this process blocks the ones its cleanup thread
  // waits for) and the default actions.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  sigset_t defaults = handled_signals();
  sigaddset(&defaults, SIGXFSZ);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  Registry& r = registry();
  pid_t pid = 0;
  int rc = 0;
  {
    const std::lock_guard<std::recursive_mutex> lock(r.mutex);
    rc = posix_spawnp(&pid, argv[0], &actions, &attr, argv, environ);
    if (rc == 0) r.children.insert(pid);
  }
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) return -1;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) break;
  }
  {
    const std::lock_guard<std::recursive_mutex> lock(r.mutex);
    r.children.erase(pid);
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace foresight
