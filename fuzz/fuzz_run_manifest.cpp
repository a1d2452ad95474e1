// Fuzz target: the ROC run manifest (file,fault_onset_s).
#include "detect/run_manifest.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return foresight::fuzz::run_parser("manifest.csv", data, size, [](const std::string& path) {
    (void)foresight::read_run_manifest(path);
  });
}
