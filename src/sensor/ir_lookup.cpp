#include "foresight/sensor/ir_lookup.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "foresight/core/error.hpp"

namespace foresight {

IrLookupTable::IrLookupTable(std::vector<double> distance_m, std::vector<double> reading,
                             std::vector<double> noise_amplitude, const std::string& origin)
    : distance_m_(std::move(distance_m)),
      reading_(std::move(reading)),
      noise_(std::move(noise_amplitude)) {
  if (distance_m_.size() < 2)
    throw InputError::in_file(origin, "IR lookup table needs at least 2 entries");
  if (reading_.size() != distance_m_.size() || noise_.size() != distance_m_.size())
    throw InputError::in_file(origin,
                              "IR lookup table: distances, readings and noise differ in length");
  for (std::size_t k = 0; k < distance_m_.size(); ++k) {
    if (!std::isfinite(distance_m_[k]) || distance_m_[k] < 0.0)
      throw InputError::in_file(origin, "IR lookup table: distance must be finite and >= 0");
    if (k > 0 && !(distance_m_[k] > distance_m_[k - 1]))
      throw InputError::in_file(origin, "IR lookup table: distances must increase strictly");
    if (!(reading_[k] >= 0.0 && reading_[k] <= kIrMaxReading))
      throw InputError::in_file(origin, "IR lookup table: reading outside [0, 4095]");
    if (!(noise_[k] >= 0.0 && noise_[k] <= kIrMaxReading))
      throw InputError::in_file(origin, "IR lookup table: noise amplitude outside [0, 4095]");
  }
  const double step = (distance_m_.back() - distance_m_.front()) / double(distance_m_.size() - 1);
  bool uniform = true;
  for (std::size_t k = 0; k < distance_m_.size(); ++k)
    uniform =
        uniform && std::abs(distance_m_[k] - (distance_m_.front() + double(k) * step)) <= 1e-12;
  uniform_step_m_ = uniform ? step : 0.0;
  inverse_step_per_m_ = uniform ? 1.0 / step : 0.0;
  last_index_ = double(distance_m_.size() - 1);
  last_segment_ = static_cast<int>(distance_m_.size()) - 2;
  segments_.clear();
  for (std::size_t k = 0; uniform && k + 1 < distance_m_.size(); ++k) {
    segments_.push_back(
        {reading_[k], reading_[k + 1] - reading_[k], noise_[k], noise_[k + 1] - noise_[k]});
  }
}

IrLookupTable::EvenSegments IrLookupTable::even_segments() const {
  static_assert(sizeof(Segment) == 4 * sizeof(double), "a segment is four doubles, unpadded");
  if (!(uniform_step_m_ > 0.0)) return {};
  return {&segments_.front().reading, distance_m_.front(), inverse_step_per_m_, last_index_,
          last_segment_};
}

void IrLookupTable::sample_between(double d_m, double& reading, double& noise_amplitude) const {
  const std::size_t k =
      static_cast<std::size_t>(std::upper_bound(distance_m_.begin(), distance_m_.end(), d_m) -
                               distance_m_.begin()) -
      1;
  const double f = (d_m - distance_m_[k]) / (distance_m_[k + 1] - distance_m_[k]);
  reading = reading_[k] + f * (reading_[k + 1] - reading_[k]);
  noise_amplitude = noise_[k] + f * (noise_[k + 1] - noise_[k]);
}

double IrLookupTable::interpolate(const std::vector<double>& values, double d_m) const {
  const std::size_t n = distance_m_.size();
  if (!(d_m > distance_m_.front())) return values.front();
  if (d_m >= distance_m_.back()) return values.back();
  std::size_t k;
  if (uniform_step_m_ > 0.0) {
    k = std::min(static_cast<std::size_t>((d_m - distance_m_.front()) / uniform_step_m_), n - 2);
  } else {
    k = static_cast<std::size_t>(std::upper_bound(distance_m_.begin(), distance_m_.end(), d_m) -
                                 distance_m_.begin()) -
        1;
  }
  const double f = (d_m - distance_m_[k]) / (distance_m_[k + 1] - distance_m_[k]);
  return values[k] + f * (values[k + 1] - values[k]);
}

}  // namespace foresight
