#include <cmath>

#include "foresight/arena.hpp"

namespace foresight {

const std::string& Arena::surface_at(double azimuth_rad) const {
  static const std::string none;
  for (auto it = panels.rbegin(); it != panels.rend(); ++it) {
    const double a = it->from_rad + std::fmod(std::fmod(azimuth_rad - it->from_rad, 2 * M_PI) + 2 * M_PI, 2 * M_PI);
    if (a <= it->to_rad) return it->surface;
  }
  return none;
}

}  // namespace foresight
