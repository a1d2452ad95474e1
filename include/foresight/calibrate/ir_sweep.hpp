#pragma once
/// \file IR sensor sweeps (`sensor,distance_mm,angle_deg,surface,reading`) and the distance-only
/// lookup table fitted from their face-on rows.
#include <array>
#include <string>
#include <vector>

#include "foresight/sensor/ir_lookup.hpp"

namespace foresight {

/// Most distinct surface names a sweep may hold: a real sweep names a handful (the recorded one
/// two), and the ray fit solves for one reflectance per surface, so thousands of names would
/// keep `calibrate ir` busy for minutes.
inline constexpr int kMaxSweepSurfaces = 64;

/// Smallest span (counts) of a sensor's mean readings over a surface's cells (every distance
/// and angle) for it to count as responding: the recorded sensors span 3996 to 4046 counts, a
/// blind or saturated sensor 0. The span must also be kSweepMinSpanToNoise times the spread of
/// its repeated readings (recorded: about 7 counts, a ratio of at least 525), so that readings
/// that are noise alone (uniform 0..4095: a span of about 2 500, a spread of about 1 200) do
/// not pass for a response either.
inline constexpr double kSweepMinSpanCounts = 100.0;
inline constexpr double kSweepMinSpanToNoise = 10.0;

/// One reading of a sweep: sensor `sensor` faced a flat sheet of `surface` at `distance_m`
/// along its nominal axis, the sheet's normal turned `angle_rad` from the axis.
struct SweepReading {
  int sensor = 0;
  double distance_m = 0.0;
  double angle_rad = 0.0;
  std::string surface;
  int reading = 0;
  long line = 0;  ///< its line in the sweep file (1-based; 0 when not read from one)
};

/// Reads a sweep CSV. Throws InputError `file:line: what` for a missing or wrong header, a short
/// row, a non-numeric or negative distance, an angle outside [-90, 90] deg, a sensor index
/// outside 0..7 or a reading outside 0..4095, for more than kMaxSweepSurfaces distinct surfaces
/// (at the line of the first beyond them), and for a file with no rows.
std::vector<SweepReading> read_sweep(const std::string& path);

/// Fits the minimal model's tables from the face-on (angle 0) readings on `surface`: at each
/// measured distance the mean reading, and the half-width of uniform noise with the same
/// variance as the readings (sqrt(3) times their standard deviation). `pooled` fits one table
/// to all sensors. Throws InputError (naming `origin`) when a sensor lacks at least two distances
/// or the sensors were not measured at the same distances, and as check_sensors_respond.
IrLookupModel fit_lookup_model(const std::vector<SweepReading>& sweep, const std::string& surface,
                               bool pooled, const std::string& origin);

/// Throws InputError naming `origin`, the sensor and the surface when a sensor's readings on a
/// surface do not respond to the sheet: the mean readings of its cells (every distance and angle
/// on that surface) span less than kSweepMinSpanCounts, or less than kSweepMinSpanToNoise times
/// the spread of its repeated readings (a blind, saturated or disconnected sensor, which a fit
/// would otherwise "explain" with a flat curve and report as converged).
void check_sensors_respond(const std::vector<SweepReading>& sweep, const std::string& origin);

/// The face-on readings (angle 0) of `sweep` on `surface`: those fit_lookup_model fits.
std::vector<SweepReading> face_on_readings(const std::vector<SweepReading>& sweep,
                                           const std::string& surface);

/// One cell of a sweep: every repeated reading of one sensor at one distance, angle and surface.
struct SweepCell {
  int sensor = 0;
  double distance_m = 0.0;
  double angle_rad = 0.0;
  std::string surface;
  std::vector<int> readings;  ///< in file order

  double mean() const;
  /// Sum of squared deviations of the readings from their mean (counts^2).
  double sum_sq_dev() const;
  /// Sample standard deviation (n - 1); 0 for one reading.
  double sd() const;
  /// Number of readings at the ADC's limits (0 or 4095).
  int clamped_count() const;
};

/// Groups a sweep into cells, ordered by sensor, surface, distance and angle.
std::vector<SweepCell> sweep_cells(const std::vector<SweepReading>& sweep);

/// The noise floor of a set of cells: the RMS spread of repeated readings within a cell,
/// sqrt(sum of squared deviations from the cell means / sum of (n - 1)) (counts); 0 when no cell
/// has two readings. Restricted to `sensor` when it is in 0..7.
double sweep_noise_floor(const std::vector<SweepCell>& cells, int sensor = -1);

/// How a sweep is split in two for cross-validation.
enum class SweepSplit {
  repeats,  ///< every cell in both halves: its 1st, 3rd, 5th... readings in half 0, the others in 1
  cells,    ///< whole cells: for each sensor and surface, a checkerboard over the (distance,
            ///< angle) grid (the parity of distance rank + angle rank chooses the half)
};

/// Half `half` (0 or 1) of `sweep` split as `split`.
std::vector<SweepReading> split_sweep(const std::vector<SweepReading>& sweep, SweepSplit split,
                                      int half);

}  // namespace foresight
