#pragma once
/// \file IR sensor sweeps (`sensor,distance_mm,angle_deg,surface,reading`) and the distance-only
/// lookup table fitted from their face-on rows.
#include <string>
#include <vector>

#include "foresight/ir_lookup.hpp"

namespace foresight {

/// One reading of a sweep: sensor `sensor` faced a flat sheet of `surface` at `distance_m`
/// along its nominal axis, the sheet's normal turned `angle_rad` from the axis.
struct SweepReading {
  int sensor = 0;
  double distance_m = 0.0;
  double angle_rad = 0.0;
  std::string surface;
  int reading = 0;
};

/// Reads a sweep CSV. Throws InputError `file:line: what` for a missing or wrong header, a short
/// row, a non-numeric or negative distance, an angle outside [-90, 90] deg, a sensor index
/// outside 0..7 or a reading outside 0..4095, and for a file with no rows.
std::vector<SweepReading> read_sweep(const std::string& path);

/// Fits the minimal model's tables from the face-on (angle 0) readings on `surface`: at each
/// measured distance the mean reading, and the half-width of uniform noise with the same
/// variance as the readings (sqrt(3) times their standard deviation). `pooled` fits one table
/// to all sensors. Throws InputError (naming `origin`) when a sensor lacks at least two distances
/// or the sensors were not measured at the same distances.
IrLookupModel fit_lookup_model(const std::vector<SweepReading>& sweep, const std::string& surface,
                               bool pooled, const std::string& origin);

}  // namespace foresight
