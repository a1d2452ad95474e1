// Long runs: the detector reads a run frame by frame and holds only the current window's frames,
// so an hour of tracking costs no more memory than a few minutes; the result is the same as
// over the whole run in memory; bad frames late in a file are still refused.
#include "foresight/track/track_stream.hpp"

#include <gtest/gtest.h>
#include <malloc.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <vector>

#include "foresight/core/error.hpp"
#include "foresight/detect/detector.hpp"
#include "foresight/model/scene.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "foresight/track/floor_track.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

constexpr double kFrameRateHz = 120.0;

/// A robot tracked at 120 Hz on a slow circle of 0.2 m radius about the arena centre, for
/// `duration_s`: generated frame by frame, never held. Records how far it was read.
class CircleStream final : public TrackStream {
 public:
  explicit CircleStream(double duration_s) : frames_(std::llround(duration_s * kFrameRateHz)) {}

  bool next(double& t_s, Pose2& pose) override {
    if (next_ > frames_) return false;
    t_s = double(next_) / kFrameRateHz;
    const double a = 0.05 * t_s;  // rad
    pose = {0.2 * std::cos(a), 0.2 * std::sin(a), wrap_angle(a + M_PI / 2)};
    last_t_s_ = t_s;
    ++next_;
    return true;
  }
  double fraction_read() const override { return double(next_) / double(frames_ + 1); }
  const std::string& source() const override { return source_; }
  double last_t_s() const { return last_t_s_; }

 private:
  long frames_;
  long next_ = 0;
  double last_t_s_ = 0.0;
  std::string source_ = "circle";
};

/// Bytes the C allocator holds for the program now (glibc's mallinfo2); 0 where it does not
/// tell (an allocator replaced by a sanitizer).
std::size_t heap_in_use() {
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;
}

/// Whether heap_in_use() sees an allocation of 4 MB.
bool heap_is_measurable() {
  const std::size_t before = heap_in_use();
  const auto block = std::make_unique<std::vector<char>>(std::size_t(4) << 20, 'x');
  return heap_in_use() >= before + (std::size_t(3) << 20);
}

DetectorSettings light_settings() {
  DetectorSettings s;
  s.period_s = 10.0;
  s.samples = 3;
  s.threads = 1;
  s.keep_endpoints = false;
  return s;
}

/// The largest growth of the heap over its size at the start, sampled every 1000 frames and
/// at every window, while detecting over `duration_s` of CircleStream.
std::size_t peak_heap_growth(double duration_s, std::size_t* windows) {
  const Scene scene = load_scene(SceneFiles{});
  const auto sim = make_simulator(scene);
  CircleStream stream(duration_s);
  const std::size_t base = heap_in_use();
  std::size_t peak = 0;
  long frames = 0;
  const auto sample = [&] {
    const std::size_t now = heap_in_use();
    peak = std::max(peak, now > base ? now - base : 0);
  };
  DetectionObserver observer;
  observer.on_frame = [&](double, const Pose2&) {
    if (++frames % 1000 == 0) sample();
  };
  observer.on_window = [&](const DetectionWindow&, double) { sample(); };
  const DetectionRun run = detect(*sim, stream, light_settings(), observer);
  sample();
  *windows = run.windows.size();
  return peak;
}

TEST(Streaming, AnHourOfTrackingNeedsNoMoreMemoryThanFiveMinutes) {
  if (!heap_is_measurable()) GTEST_SKIP() << "this allocator does not report its use";
  std::size_t short_windows = 0, long_windows = 0;
  const std::size_t short_peak = peak_heap_growth(300.0, &short_windows);
  const std::size_t long_peak = peak_heap_growth(3600.0, &long_windows);
  EXPECT_EQ(short_windows, 30u);
  EXPECT_EQ(long_windows, 360u);
  // Holding the hour's 432,000 frames (time and pose, 32 bytes each) would add 13.8 MB; the
  // 330 extra window records are a few hundred bytes each.
  EXPECT_LT(long_peak, short_peak + (std::size_t(1) << 20))
      << "5 min: " << short_peak << " B, 1 h: " << long_peak << " B";
}

TEST(Streaming, ReadsNoFurtherThanTheFrameAfterEachWindow) {
  const Scene scene = load_scene(SceneFiles{});
  const auto sim = make_simulator(scene);
  CircleStream stream(60.0);
  DetectionObserver observer;
  int seen = 0;
  observer.on_window = [&](const DetectionWindow& w, double fraction) {
    ++seen;
    EXPECT_LE(stream.last_t_s(), w.t1_s + 1.0 / kFrameRateHz + 1e-9) << w.index;
    if (w.t1_s < 60.0 - 1e-9) EXPECT_GT(stream.last_t_s(), w.t1_s) << w.index;
    EXPECT_NEAR(fraction, w.t1_s / 60.0, 0.01) << w.index;
  };
  const DetectionRun run = detect(*sim, stream, light_settings(), observer);
  EXPECT_EQ(seen, 6);
  EXPECT_EQ(run.windows.size(), 6u);
}

TEST(Streaming, GivesTheSameWindowsAsTheWholeRunInMemory) {
  const Scene scene = load_scene(SceneFiles{});
  const auto sim = make_simulator(scene);
  const std::string file = test::repo_path("data/sample/long/fault_at_60s_a.tracking.csv");
  DetectorSettings s;
  s.period_s = 5.0;
  s.samples = 10;
  s.threads = 2;
  const DetectionRun whole =
      detect(*sim, load_robot_track(file, "epuck", UpAxis::y, scene.calibration.tracking), s);
  const auto stream = open_track_stream(file, "epuck", UpAxis::y, scene.calibration.tracking);
  const DetectionRun streamed = detect(*sim, *stream, s);
  ASSERT_EQ(streamed.windows.size(), whole.windows.size());
  ASSERT_EQ(whole.windows.size(), 24u);
  for (std::size_t i = 0; i < whole.windows.size(); ++i) {
    const DetectionWindow &a = whole.windows[i], &b = streamed.windows[i];
    EXPECT_EQ(a.skipped, b.skipped) << i;
    EXPECT_EQ(a.start.x_m, b.start.x_m) << i;
    EXPECT_EQ(a.observed.y_m, b.observed.y_m) << i;
    EXPECT_EQ(a.distance_m, b.distance_m) << i;
    EXPECT_EQ(a.mahalanobis, b.mahalanobis) << i;
    EXPECT_EQ(a.fault, b.fault) << i;
    EXPECT_EQ(a.endpoints.size(), b.endpoints.size()) << i;
  }
  EXPECT_EQ(streamed.first_alarm_s, whole.first_alarm_s);
}

TEST(Streaming, ABadFrameLateInTheFileIsRefusedWithItsLine) {
  const Scene scene = load_scene(SceneFiles{});
  const auto sim = make_simulator(scene);
  test::ScratchDir dir;
  std::ofstream out(dir.file("run.csv"));
  out << "t_s,x_m,y_m,theta_rad\n";
  for (int i = 0; i <= 3000; ++i) out << i * 0.01 << ",0.1,0.0,0.0\n";
  out << "30.01,0.1,nan,0.0\n";
  out.close();
  const auto stream = open_track_stream(dir.file("run.csv"), "", UpAxis::y, {});
  test::expect_input_error([&] { detect(*sim, *stream, light_settings()); }, dir.file("run.csv"),
                           3003, "y_m is not a finite number");
}

}  // namespace
}  // namespace foresight
