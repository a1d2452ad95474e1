// Fuzz target: a tracked run as the detector reads it (pose CSV path, pivot offset, gaps).
#include "foresight/track/floor_track.hpp"
#include "foresight/track/tracked_pose.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return foresight::fuzz::run_parser("run.csv", data, size, [](const std::string& path) {
    const foresight::TrackingCalibration pivot{0.003, -0.001};
    const foresight::RobotTrack track =
        foresight::load_robot_track(path, "epuck", foresight::UpAxis::y, pivot);
    (void)track;
  });
}
