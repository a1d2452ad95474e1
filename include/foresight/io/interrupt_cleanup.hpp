#pragma once
/// \file What an interrupted run leaves behind: nothing. Temporary files and folders are
/// registered while they exist and child processes while they run; on SIGINT, SIGTERM or SIGHUP
/// a thread removes the temporaries, stops the children and ends the process by the same signal.
#include <sys/types.h>

#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace foresight {

/// Starts the thread that handles SIGINT, SIGTERM and SIGHUP, and ignores SIGXFSZ (a write over
/// the file-size limit then fails as an error, which removes its temporary). Call at the start
/// of main, before any other thread exists (threads inherit the blocked signals). Idempotent.
void install_interrupt_cleanup();

/// While `flag` is registered, the first SIGINT, SIGTERM or SIGHUP sets it instead of ending the
/// process (a live run then ends as at the end of its input and reports); a second one ends the
/// process as before. nullptr unregisters.
void stop_on_interrupt(std::atomic<bool>* flag);

/// Runs `place`, which puts a run's outputs (`targets`) in place, so that an interrupt cannot
/// come in the middle of it (the cleanup waits). Once outputs are in place in the user's
/// folders (not inside a registered temporary folder), the run's result is whole and it is
/// finishing: a later interrupt no longer ends the process, so that an interrupted run either
/// leaves the folders as they were or ends normally with its result.
void place_outputs(const std::vector<std::string>& targets, const std::function<void()>& place);

/// After place_outputs, for a run that goes on to more work (the next job of a sweep): an
/// interrupt ends the process again (the outputs placed so far stay), and one that came since
/// they were placed ends it now.
void resume_interrupts();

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
