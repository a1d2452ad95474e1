// Fuzz target: the plain pose CSV reader, and writing back what it read.
#include "foresight/track/pose_csv.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return foresight::fuzz::run_parser("poses.csv", data, size, [](const std::string& path) {
    (void)foresight::format_pose_csv(foresight::read_pose_csv(path));
  });
}
