#pragma once
/// \file The distance-only IR response of the paper's minimal model: a lookup table.
///
/// For a sensor whose axis meets a surface at distance d (metres, along the axis), the reading
/// is
///     reading(d) = R_k + (R_{k+1} - R_k) (d - d_k) / (d_{k+1} - d_k),  d_k <= d <= d_{k+1}
/// (linear interpolation in the table; held at the first entry below d_0 and at the last entry
/// beyond d_n, where the sensor sees only ambient light), plus uniform noise
///     n ~ U(-a(d), a(d))
/// with the half-width a(d) interpolated the same way, and the sum rounded to an integer count
/// and clamped to [0, 4095]. The table is measured face-on (incidence angle 0) on one surface;
/// angle and reflectance are ignored, which is the reality gap this model has.
#include <array>
#include <string>
#include <vector>

#include "foresight/core/robot_io.hpp"
#include "foresight/export.hpp"

namespace foresight {

/// One sensor's table. Values, not behaviour: built by calibration, validated on load.
class FORESIGHT_API IrLookupTable {
 public:
  IrLookupTable() = default;
  /// Builds a table; throws InputError (naming `origin`) unless the distances are finite,
  /// non-negative and strictly increasing, the sizes match, there are at least two entries,
  /// readings are in [0, 4095] and noise half-widths are non-negative.
  IrLookupTable(std::vector<double> distance_m, std::vector<double> reading,
                std::vector<double> noise_amplitude, const std::string& origin);

  /// Mean reading (counts) at distance `d_m`; no allocation, no exceptions.
  double reading_at(double d_m) const { return interpolate(reading_, d_m); }
  /// Half-width (counts) of the uniform noise at distance `d_m`.
  double noise_at(double d_m) const { return interpolate(noise_, d_m); }
  /// Mean reading and noise half-width at `d_m` in one interpolation (the simulators' hot path).
  void sample(double d_m, double& reading, double& noise_amplitude) const {
    if (uniform_step_m_ > 0.0) {
      // Evenly spaced: the index from the distance, clamped to the table (a NaN to its start),
      // without branches.
      double x = (d_m - distance_m_.front()) * inverse_step_per_m_;
      x = x > 0.0 ? x : 0.0;
      x = x < last_index_ ? x : last_index_;
      // int, not size_t: one conversion instruction each way.
      int k = static_cast<int>(x);
      k = k < last_segment_ ? k : last_segment_;
      const double f = x - double(k);
      const Segment& s = segments_[static_cast<std::size_t>(k)];
      reading = s.reading + f * s.reading_slope;
      noise_amplitude = s.noise + f * s.noise_slope;
    } else if (!(d_m > distance_m_.front())) {
      reading = reading_.front();
      noise_amplitude = noise_.front();
    } else if (d_m >= distance_m_.back()) {
      reading = reading_.back();
      noise_amplitude = noise_.back();
    } else {
      sample_between(d_m, reading, noise_amplitude);
    }
  }
  /// The evenly spaced table as sample() reads it, for a simulator that looks up several
  /// distances at once: x = clamp((d - first_m) inverse_step_per_m, 0, last_index), segment
  /// k = min(trunc(x), last_segment), f = x - k, and four doubles a segment at segments + 4 k:
  /// the reading at entry k, its increment to entry k + 1, the noise half-width and its
  /// increment. `segments` is null when the distances are not evenly spaced.
  struct EvenSegments {
    const double* segments = nullptr;
    double first_m = 0.0, inverse_step_per_m = 0.0, last_index = 0.0;
    int last_segment = 0;
  };
  EvenSegments even_segments() const;
  /// Distance beyond which the reading is constant (the last table entry).
  double max_distance_m() const { return distance_m_.back(); }

  const std::vector<double>& distance_m() const { return distance_m_; }
  const std::vector<double>& reading() const { return reading_; }
  const std::vector<double>& noise_amplitude() const { return noise_; }

 private:
  double interpolate(const std::vector<double>& values, double d_m) const;
  void sample_between(double d_m, double& reading, double& noise_amplitude) const;

  std::vector<double> distance_m_{0.0, 1.0};
  std::vector<double> reading_{0.0, 0.0};
  std::vector<double> noise_{0.0, 0.0};
  double uniform_step_m_ = 0.0;      ///< > 0 when the distances are evenly spaced (O(1) lookup)
  double inverse_step_per_m_ = 0.0;  ///< 1 / uniform_step_m_
  double last_index_ = 1.0;          ///< n - 1
  int last_segment_ = 0;             ///< n - 2
  /// Entry k and the increments to entry k + 1, for k < n - 1 (when evenly spaced).
  struct Segment {
    double reading, reading_slope, noise, noise_slope;
  };
  std::vector<Segment> segments_;
};

/// The minimal model's sensor calibration: one table per sensor (identical tables when pooled).
struct IrLookupModel {
  std::string surface = "arena_wall";  ///< the surface the tables were measured on
  bool pooled = false;                 ///< one table fitted to all sensors together
  std::array<IrLookupTable, kIrSensorCount> sensors{};
};

}  // namespace foresight
