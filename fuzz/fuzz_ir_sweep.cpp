// Fuzz target: the IR sweep reader and the lookup-table fit on whatever it accepted.
#include "foresight/calibrate/ir_sweep.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return foresight::fuzz::run_parser("sweep.csv", data, size, [](const std::string& path) {
    const auto sweep = foresight::read_sweep(path);
    (void)foresight::fit_lookup_model(sweep, "arena_wall", false, path);
  });
}
