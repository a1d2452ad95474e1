// `foresight bench` in a build configured with -DFORESIGHT_BUILD_BENCH=OFF, which builds no bench
// code (the suite, bench/suite/, is not compiled): the verb is listed, takes any flags and
// refuses to run, saying why (verb_bench.cpp is the verb of a build with the bench).
#include <string>

#include "cli/verbs.hpp"
#include "foresight/core/error.hpp"

namespace foresight::cli {
namespace {
namespace bench_absent_verb {

struct NoOptions {};

void add_bench_verb(CLI::App& app) {
  const Verb<NoOptions> verb = add_verb<NoOptions>(
      app, "bench", "the speed-versus-accuracy suite (not in this build)", [](const NoOptions&) {
        throw InputError(
            "bench: this foresight was built without the bench suite "
            "(-DFORESIGHT_BUILD_BENCH=OFF); configure with -DFORESIGHT_BUILD_BENCH=ON for it");
      });
  verb.cmd->allow_extras();
}

const bool kRegistered = register_verb(90, add_bench_verb);

}  // namespace bench_absent_verb
}  // namespace
}  // namespace foresight::cli
