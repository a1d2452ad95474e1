#pragma once
/// \file What an interrupted run leaves behind: nothing. Temporary files and folders are
/// registered while they exist and child processes while they run; on SIGINT, SIGTERM or SIGHUP
/// a thread removes the temporaries, stops the children and ends the process by the same signal.
#include <sys/types.h>

#include <string>

namespace foresight {

/// Starts the thread that handles SIGINT, SIGTERM and SIGHUP, and ignores SIGXFSZ (a write over
/// the file-size limit then fails as an error, which removes its temporary). Call at the start
/// of main, before any other thread exists (threads inherit the blocked signals). Idempotent.
void install_interrupt_cleanup();

/// Creates a temporary file from `pattern` (mkstemp: ends in XXXXXX, replaced in place) and
/// registers it; returns its descriptor, or -1 with errno set.
int create_temporary_file(std::string& pattern);
/// Creates a temporary directory from `pattern` (mkdtemp) and registers it; false on failure.
bool create_temporary_directory(std::string& pattern);
/// Forgets a temporary (renamed into place or removed by its owner).
void forget_temporary(const std::string& path);

/// Starts `argv[0]` (searched in PATH) with `argv`, its stdout sent to stderr (or both to
/// /dev/null when `quiet`), registered as a child to stop on an interrupt; waits for it.
/// Returns its exit status, or -1 when it could not start or died by a signal.
int run_child(char* const* argv, bool quiet);

}  // namespace foresight
