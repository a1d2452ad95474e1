// Fuzz target: a live stream (frame lines, a pose CSV or a Motive export) read as detect --follow
// reads it, each body's frames through its own live detector: a bad line, a frame far beyond the
// rest, a clock before 0, an overlong line or a control character in a name is skipped or
// refused, in time and memory bounded by the stream's frames (LiveDetector::max_windows).
#include "foresight/detect/live_monitor.hpp"
#include "foresight/model/scene.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "foresight/track/body_stream.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const foresight::Scene scene = foresight::load_scene(foresight::SceneFiles{});
  static const auto simulator = foresight::make_simulator(scene);
  return foresight::fuzz::run_parser("stream.csv", data, size, [](const std::string& path) {
    foresight::BodyStreamOptions options;
    options.live = true;
    options.on_problem = [](const std::string&) {};
    const auto stream = foresight::open_body_stream(path, options);
    foresight::DetectorSettings settings;  // short, small windows: many of them, quickly
    settings.period_s = 0.5;
    settings.samples = 3;
    settings.threads = 1;
    settings.keep_endpoints = false;
    foresight::LiveMonitor monitor(*simulator, settings, 2.0);
    monitor.run(*stream, [](const foresight::LiveEvent&) {});
    (void)monitor.summary(*stream);
  });
}
