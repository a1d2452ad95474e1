#include "foresight/calibrate/ir_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <tuple>

#include "foresight/core/error.hpp"
#include "io/csv_reader.hpp"

namespace foresight {

std::vector<SweepReading> read_sweep(const std::string& path) {
  io::CsvReader csv(path);
  std::vector<std::string> f;
  const std::vector<std::string> header{"sensor", "distance_mm", "angle_deg", "surface", "reading"};
  if (!csv.next(f)) throw InputError::in_file(path, "empty file (expected a sweep header)");
  if (f != header)
    throw InputError::at_line(path, csv.line(),
                              "expected header sensor,distance_mm,angle_deg,surface,reading");
  std::vector<SweepReading> rows;
  std::set<std::string> surfaces;
  while (csv.next(f)) {
    if (f.size() == 1 && f[0].empty()) continue;
    if (f.size() != header.size())
      throw InputError::at_line(path, csv.line(),
                                "expected 5 fields, found " + std::to_string(f.size()));
    SweepReading r;
    const long sensor = csv.integer(f[0], "sensor");
    if (sensor < 0 || sensor >= kIrSensorCount)
      throw InputError::at_line(path, csv.line(), "sensor index " + f[0] + " is outside 0..7");
    r.sensor = static_cast<int>(sensor);
    const double d_mm = csv.number(f[1], "distance_mm");
    if (d_mm < 0.0) throw InputError::at_line(path, csv.line(), "distance_mm is negative: " + f[1]);
    r.distance_m = d_mm * 1e-3;
    const double a_deg = csv.number(f[2], "angle_deg");
    if (std::abs(a_deg) > 90.0)
      throw InputError::at_line(path, csv.line(), "angle_deg outside [-90, 90]: " + f[2]);
    r.angle_rad = a_deg * M_PI / 180.0;
    if (f[3].empty()) throw InputError::at_line(path, csv.line(), "surface is empty");
    r.surface = f[3];
    if (surfaces.insert(r.surface).second && int(surfaces.size()) > kMaxSweepSurfaces)
      throw InputError::at_line(path, csv.line(),
                                "more than " + std::to_string(kMaxSweepSurfaces) +
                                    " distinct surfaces (the sheets a sweep measured); '" +
                                    r.surface + "' is one too many");
    const long reading = csv.integer(f[4], "reading");
    if (reading < 0 || reading > kIrMaxReading)
      throw InputError::at_line(path, csv.line(), "reading " + f[4] + " is outside 0..4095");
    r.reading = static_cast<int>(reading);
    r.line = csv.line();
    rows.push_back(std::move(r));
  }
  if (rows.empty()) throw InputError::in_file(path, "sweep holds no readings");
  return rows;
}

namespace {

struct Moments {
  double n = 0, sum = 0, sum_sq = 0;
  void add(double x) { n += 1, sum += x, sum_sq += x * x; }
  double mean() const { return sum / n; }
  double variance() const {
    return n > 1 ? std::max(0.0, (sum_sq - sum * sum / n) / (n - 1)) : 0.0;
  }
};

// Distances in whole micrometres, so that equal sweep distances compare equal.
long distance_key(double d_m) { return std::lround(d_m * 1e6); }

IrLookupTable table_from(const std::map<long, Moments>& cells, const std::string& origin) {
  std::vector<double> d, reading, noise;
  for (const auto& [key, m] : cells) {
    d.push_back(double(key) * 1e-6);
    reading.push_back(m.mean());
    noise.push_back(std::sqrt(3.0 * m.variance()));
  }
  return IrLookupTable(d, reading, noise, origin);
}

}  // namespace

std::vector<SweepReading> face_on_readings(const std::vector<SweepReading>& sweep,
                                           const std::string& surface) {
  std::vector<SweepReading> out;
  for (const SweepReading& r : sweep)
    if (r.surface == surface && r.angle_rad == 0.0) out.push_back(r);
  return out;
}

IrLookupModel fit_lookup_model(const std::vector<SweepReading>& sweep, const std::string& surface,
                               bool pooled, const std::string& origin) {
  std::array<std::map<long, Moments>, kIrSensorCount> per_sensor;
  std::map<long, Moments> all;
  for (const SweepReading& r : face_on_readings(sweep, surface)) {
    per_sensor[r.sensor][distance_key(r.distance_m)].add(r.reading);
    all[distance_key(r.distance_m)].add(r.reading);
  }
  IrLookupModel model;
  model.surface = surface;
  model.pooled = pooled;
  for (int i = 0; i < kIrSensorCount; ++i) {
    const auto& cells = per_sensor[i];
    if (cells.size() < 2)
      throw InputError::in_file(origin, "sensor " + std::to_string(i) +
                                            " has face-on readings on '" + surface +
                                            "' at fewer than 2 distances");
    if (cells.size() != all.size())
      throw InputError::in_file(
          origin,
          "sensor " + std::to_string(i) + " was not measured at the same distances as the others");
    model.sensors[i] = table_from(pooled ? all : cells, origin);
  }
  check_sensors_respond(sweep, origin);
  return model;
}

double SweepCell::mean() const {
  double sum = 0.0;
  for (int r : readings) sum += r;
  return readings.empty() ? 0.0 : sum / double(readings.size());
}

double SweepCell::sum_sq_dev() const {
  const double m = mean();
  double sum = 0.0;
  for (int r : readings) sum += (r - m) * (r - m);
  return sum;
}

double SweepCell::sd() const {
  return readings.size() > 1 ? std::sqrt(sum_sq_dev() / double(readings.size() - 1)) : 0.0;
}

int SweepCell::clamped_count() const {
  return static_cast<int>(std::count_if(readings.begin(), readings.end(),
                                        [](int r) { return r <= 0 || r >= kIrMaxReading; }));
}

namespace {
// Angles in whole microradians, for the same reason as distances.
long angle_key(double a_rad) { return std::lround(a_rad * 1e6); }
using CellKey = std::tuple<int, std::string, long, long>;
CellKey key_of(const SweepReading& r) {
  return {r.sensor, r.surface, distance_key(r.distance_m), angle_key(r.angle_rad)};
}
}  // namespace

void check_sensors_respond(const std::vector<SweepReading>& sweep, const std::string& origin) {
  const std::vector<SweepCell> cells = sweep_cells(sweep);  // by sensor, then surface
  for (std::size_t a = 0; a < cells.size();) {
    std::size_t b = a;
    double lo = cells[a].mean(), hi = lo, sum_sq = 0.0, dof = 0.0;
    for (; b < cells.size() && cells[b].sensor == cells[a].sensor &&
           cells[b].surface == cells[a].surface;
         ++b) {
      lo = std::min(lo, cells[b].mean());
      hi = std::max(hi, cells[b].mean());
      sum_sq += cells[b].sum_sq_dev();
      dof += cells[b].readings.empty() ? 0.0 : double(cells[b].readings.size() - 1);
    }
    const double span = hi - lo, spread = dof > 0.0 ? std::sqrt(sum_sq / dof) : 0.0;
    if (b - a >= 2 && (span < kSweepMinSpanCounts || span < kSweepMinSpanToNoise * spread)) {
      char figures[160];
      std::snprintf(figures, sizeof figures,
                    "its mean readings span %.1f counts over %zu cells, against a spread of "
                    "%.1f counts between repeated readings",
                    span, b - a, spread);
      throw InputError::in_file(
          origin, "sensor " + std::to_string(cells[a].sensor) + " does not respond on '" +
                      cells[a].surface + "' (blind, saturated or disconnected?): " + figures +
                      " (at least " + number_text(kSweepMinSpanCounts) + " counts and " +
                      number_text(kSweepMinSpanToNoise) + " times the spread needed)");
    }
    a = b;
  }
}

std::vector<SweepCell> sweep_cells(const std::vector<SweepReading>& sweep) {
  std::map<CellKey, SweepCell> cells;
  for (const SweepReading& r : sweep) {
    SweepCell& c = cells[key_of(r)];
    if (c.readings.empty()) c = SweepCell{r.sensor, r.distance_m, r.angle_rad, r.surface, {}};
    c.readings.push_back(r.reading);
  }
  std::vector<SweepCell> out;
  out.reserve(cells.size());
  for (auto& kv : cells) out.push_back(std::move(kv.second));
  return out;
}

double sweep_noise_floor(const std::vector<SweepCell>& cells, int sensor) {
  double sum_sq = 0.0, dof = 0.0;
  for (const SweepCell& c : cells) {
    if (sensor >= 0 && sensor < kIrSensorCount && c.sensor != sensor) continue;
    if (c.readings.size() < 2) continue;
    sum_sq += c.sum_sq_dev();
    dof += double(c.readings.size() - 1);
  }
  return dof > 0.0 ? std::sqrt(sum_sq / dof) : 0.0;
}

std::vector<SweepReading> split_sweep(const std::vector<SweepReading>& sweep, SweepSplit split,
                                      int half) {
  std::vector<SweepReading> out;
  if (split == SweepSplit::repeats) {
    std::map<CellKey, int> seen;
    for (const SweepReading& r : sweep)
      if (seen[key_of(r)]++ % 2 == half) out.push_back(r);
    return out;
  }
  // Ranks of distances and angles, per sensor and surface.
  std::map<std::pair<int, std::string>, std::pair<std::set<long>, std::set<long>>> grids;
  for (const SweepReading& r : sweep) {
    auto& g = grids[{r.sensor, r.surface}];
    g.first.insert(distance_key(r.distance_m));
    g.second.insert(angle_key(r.angle_rad));
  }
  const auto rank = [](const std::set<long>& s, long k) {
    return std::distance(s.begin(), s.find(k));
  };
  for (const SweepReading& r : sweep) {
    const auto& g = grids[{r.sensor, r.surface}];
    const long parity =
        (rank(g.first, distance_key(r.distance_m)) + rank(g.second, angle_key(r.angle_rad))) % 2;
    if (parity == half) out.push_back(r);
  }
  return out;
}

}  // namespace foresight
