// Fuzz target: the on-board log reader.
#include "foresight/track/onboard_log.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return foresight::fuzz::run_parser("log.csv", data, size, [](const std::string& path) {
    (void)foresight::read_onboard_log(path);
  });
}
