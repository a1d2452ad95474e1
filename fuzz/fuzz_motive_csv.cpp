// Fuzz target: the OptiTrack Motive CSV importer and the floor mapping.
#include "foresight/track/floor_track.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return foresight::fuzz::run_parser("take.csv", data, size, [](const std::string& path) {
    const foresight::MotiveTake take = foresight::read_motive_csv(path);
    for (const auto& body : take.bodies) {
      (void)foresight::to_floor_track(body, foresight::UpAxis::y);
      (void)foresight::to_floor_track(body, foresight::UpAxis::z);
    }
  });
}
