// Fuzz target: the YAML settings files (calibration and fidelity); the first byte picks which.
#include "foresight/model/calibration.hpp"
#include "foresight/model/fidelity.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool fidelity = (data[0] & 1) != 0;
  return foresight::fuzz::run_parser(
      fidelity ? "fidelity.yaml" : "calibration.yaml", data + 1, size - 1,
      [fidelity](const std::string& path) {
        if (fidelity)
          (void)foresight::load_fidelity(path);
        else
          (void)foresight::format_calibration_yaml(foresight::load_calibration(path));
      });
}
