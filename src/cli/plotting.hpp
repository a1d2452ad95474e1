#pragma once
// Running helper programs from the command: the Python that draws the figures.
#include <string>
#include <vector>

namespace foresight::cli {

/// Runs `args` (args[0] looked up in PATH) with its stdout sent to our stderr (so that --json
/// output stays clean), or both to /dev/null when `quiet`. Returns the exit status, or -1 when
/// the program could not be started.
int run_program(const std::vector<std::string>& args, bool quiet);

/// The Python that draws: $FORESIGHT_PYTHON when set, else Debian's /usr/bin/python3 (where
/// python3-matplotlib lives), else the first `python3` in PATH; the first of these that imports
/// matplotlib. (A python3 earlier in PATH, e.g. from pyenv, may lack Debian's packages.) Throws
/// InputError ("needs python3 with matplotlib ...") when none does.
std::string plotting_python();

}  // namespace foresight::cli
