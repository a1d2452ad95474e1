// Reading OptiTrack Motive CSV exports frame by frame (see foresight/track/motive_csv.hpp for the
// accepted format).
#include "track/motive_frame_reader.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "foresight/core/error.hpp"
#include "io/csv_reader.hpp"
#include "io/file_checks.hpp"

namespace foresight {
namespace {

using Row = std::vector<std::string>;

/// Largest accepted deviation of a quaternion's length from 1 (exports round to 6 decimals).
constexpr double kQuaternionLengthTolerance = 1e-2;
/// Pose cells of a rigid body per frame: rotation X, Y, Z, W then position X, Y, Z.
constexpr std::size_t kPoseCells = 7;

/// Field `c` of `row` without surrounding blanks, "" beyond its end.
std::string cell(const Row& row, std::size_t c) {
  return c < row.size() ? io::trimmed(row[c]) : "";
}

bool is_blank(const Row& row) {
  for (const std::string& f : row)
    if (!io::trimmed(f).empty()) return false;
  return true;
}

/// Number of fields up to the last non-empty one.
std::size_t used_width(const Row& row) {
  std::size_t n = row.size();
  while (n > 0 && io::trimmed(row[n - 1]).empty()) --n;
  return n;
}

struct HeaderRow {
  Row fields;
  long line = 0;  ///< 0: the row is absent
};

/// The rows before the data: settings, Type, Name, ID, the column groups, and `Frame`.
struct Header {
  HeaderRow settings, type, name, id, group, frame;
};

/// Reads the header rows up to and including the `Frame` row.
Header read_header(io::CsvReader& in) {
  Header h;
  HeaderRow previous;
  Row row;
  while (in.next(row)) {
    if (is_blank(row)) {
      previous = HeaderRow{};
      continue;
    }
    const std::string first = cell(row, 0);
    if (h.settings.line == 0) {
      if (first != "Format Version") {
        throw InputError::at_line(in.path(), in.line(),
                                  "not an OptiTrack Motive CSV export: the first row does not "
                                  "start with 'Format Version'");
      }
      h.settings = HeaderRow{row, in.line()};
      continue;
    }
    if (first == "Frame") {
      h.frame = HeaderRow{row, in.line()};
      h.group = previous;
      return h;
    }
    const std::string label = cell(row, 1);
    HeaderRow current{row, in.line()};
    if (first.empty() && label == "Type") h.type = current;
    if (first.empty() && label == "Name") h.name = current;
    if (first.empty() && label == "ID") h.id = current;
    previous = std::move(current);
  }
  throw InputError::at_line(in.path(), in.line(),
                            "no 'Frame' header row before the end of the file (truncated, or "
                            "not a Motive export)");
}

/// The `key,value,key,value...` pairs of the settings row.
std::map<std::string, std::string> settings_of(const HeaderRow& row) {
  std::map<std::string, std::string> settings;
  for (std::size_t i = 0; i + 1 < row.fields.size(); i += 2)
    settings[io::trimmed(row.fields[i])] = cell(row.fields, i + 1);
  return settings;
}

/// Metres per file length unit; throws for units other than Meters and Millimeters.
double metres_per_unit(const std::map<std::string, std::string>& settings, const std::string& path,
                       long line) {
  const auto it = settings.find("Length Units");
  if (it == settings.end() || it->second == "Meters") return 1.0;
  if (it->second == "Millimeters") return 1e-3;
  throw InputError::at_line(path, line,
                            "Length Units '" + it->second +
                                "' is not supported: export the take in Meters or Millimeters");
}

void require_quaternions(const std::map<std::string, std::string>& settings,
                         const std::string& path, long line) {
  const auto it = settings.find("Rotation Type");
  if (it == settings.end() || it->second == "Quaternion") return;
  throw InputError::at_line(path, line,
                            "Rotation Type '" + it->second +
                                "' (Euler angles) is not supported: export the take with "
                                "Rotation Type Quaternion");
}

}  // namespace

namespace track {
/// Where one rigid body's cells are in a data row.
struct BodyColumns {
  std::string name;
  std::string id;
  /// Rotation X, Y, Z, W then Position X, Y, Z; kMissing until found.
  std::array<std::size_t, kPoseCells> pose{};
  std::array<std::string, kPoseCells> label;  ///< for messages, e.g. "epuck Position X"
  std::vector<std::pair<std::size_t, std::string>> extra;  ///< other numeric cells, with labels
};

}  // namespace track

namespace {

using track::BodyColumns;

constexpr std::size_t kMissing = static_cast<std::size_t>(-1);

/// Index of the pose cell for (group, axis), or kMissing when the pair is not a pose cell.
std::size_t pose_cell(const std::string& group, const std::string& axis) {
  static const std::array<std::pair<const char*, const char*>, kPoseCells> cells{
      {{"Rotation", "X"},
       {"Rotation", "Y"},
       {"Rotation", "Z"},
       {"Rotation", "W"},
       {"Position", "X"},
       {"Position", "Y"},
       {"Position", "Z"}}};
  for (std::size_t k = 0; k < kPoseCells; ++k)
    if (group == cells[k].first && axis == cells[k].second) return k;
  return kMissing;
}

BodyColumns& body_named(std::vector<BodyColumns>& bodies, const std::string& name) {
  for (BodyColumns& b : bodies)
    if (b.name == name) return b;
  BodyColumns b;
  b.name = name;
  b.pose.fill(kMissing);
  bodies.push_back(std::move(b));
  return bodies.back();
}

/// Checks that the rows needed to locate the columns are there.
void require_header_rows(const Header& h, const std::string& path) {
  const auto missing = [&](const char* what) {
    return InputError::at_line(path, h.frame.line,
                               std::string("no '") + what + "' header row above the 'Frame' row");
  };
  if (h.type.line == 0) throw missing("Type");
  if (h.name.line == 0) throw missing("Name");
  if (h.group.line == 0 || h.group.line == h.settings.line || h.group.line == h.name.line ||
      h.group.line == h.type.line || h.group.line == h.id.line) {
    throw InputError::at_line(path, h.frame.line,
                              "the row above 'Frame' must group the columns (Rotation, "
                              "Position...)");
  }
  const std::string time = cell(h.frame.fields, 1);
  if (time.rfind("Time", 0) != 0) {
    throw InputError::at_line(
        path, h.frame.line,
        "second column of the 'Frame' row is '" + time + "', expected 'Time (Seconds)'");
  }
}

/// Finds the rigid bodies' columns; throws when one lacks a pose cell or there is none.
std::vector<BodyColumns> locate_bodies(const Header& h, std::size_t width,
                                       const std::string& path) {
  std::vector<BodyColumns> bodies;
  std::vector<std::string> other_types;
  for (std::size_t c = 2; c < width; ++c) {
    const std::string type = cell(h.type.fields, c);
    if (type != "Rigid Body") {
      if (!type.empty()) other_types.push_back(type);
      continue;
    }
    const std::string name = cell(h.name.fields, c);
    if (name.empty()) {
      throw InputError::at_line(path, h.name.line,
                                "column " + std::to_string(c + 1) + ": rigid body without a name");
    }
    if (has_control_character(name)) {
      throw InputError::at_line(path, h.name.line,
                                "column " + std::to_string(c + 1) + ": rigid body name '" + name +
                                    "' holds a control character");
    }
    BodyColumns& body = body_named(bodies, name);
    if (h.id.line != 0 && body.id.empty()) body.id = cell(h.id.fields, c);
    const std::string group = cell(h.group.fields, c);
    const std::string axis = cell(h.frame.fields, c);
    std::string label = name;
    for (const std::string* part : {&group, &axis}) {
      if (!part->empty()) label.append(" ").append(*part);
    }
    const std::size_t k = pose_cell(group, axis);
    if (k == kMissing) {
      body.extra.emplace_back(c, label);
    } else if (body.pose[k] != kMissing) {
      throw InputError::at_line(
          path, h.frame.line,
          "column " + std::to_string(c + 1) + ": a second '" + label + "' column");
    } else {
      body.pose[k] = c;
      body.label[k] = label;
    }
  }
  if (bodies.empty()) {
    std::string found;
    for (const std::string& t : other_types) {
      if (found.find("'" + t + "'") == std::string::npos)
        found += (found.empty() ? "" : ", ") + ("'" + t + "'");
    }
    throw InputError::at_line(
        path, h.type.line,
        "no 'Rigid Body' columns" +
            (found.empty() ? std::string() : " (column types: " + found + ")"));
  }
  for (const BodyColumns& b : bodies) {
    if (b.pose[3] == kMissing && b.pose[0] != kMissing) {
      throw InputError::at_line(path, h.frame.line,
                                "rigid body '" + b.name +
                                    "' has no Rotation W column: Euler rotations are not "
                                    "supported, export quaternions");
    }
    static const std::array<const char*, kPoseCells> names{"Rotation X", "Rotation Y", "Rotation Z",
                                                           "Rotation W", "Position X", "Position Y",
                                                           "Position Z"};
    for (std::size_t k = 0; k < kPoseCells; ++k) {
      if (b.pose[k] == kMissing) {
        throw InputError::at_line(path, h.frame.line,
                                  "rigid body '" + b.name + "' has no " + names[k] + " column");
      }
    }
  }
  return bodies;
}

/// Reads one body's cells of the current row.
TrackedSample read_sample(const io::CsvReader& in, const Row& row, const BodyColumns& body,
                          double metres_per_unit) {
  TrackedSample s;
  std::size_t empty = 0;
  for (const std::size_t c : body.pose) empty += io::trimmed(row[c]).empty() ? 1 : 0;
  if (empty == kPoseCells) return s;
  if (empty > 0) {
    for (std::size_t k = 0; k < kPoseCells; ++k) {
      if (io::trimmed(row[body.pose[k]]).empty()) {
        throw InputError::at_line(in.path(), in.line(),
                                  "rigid body '" + body.name + "' is only partly tracked: its " +
                                      body.label[k] + " cell is empty");
      }
    }
  }
  std::array<double, kPoseCells> v{};
  for (std::size_t k = 0; k < kPoseCells; ++k) v[k] = in.number(row[body.pose[k]], body.label[k]);
  for (const auto& [c, label] : body.extra)
    if (!io::trimmed(row[c]).empty()) in.number(row[c], label);
  for (std::size_t k = 4; k < kPoseCells; ++k) {
    v[k] *= metres_per_unit;
    if (std::abs(v[k]) > io::kMaxAbsCoordinateM) {
      throw InputError::at_line(in.path(), in.line(),
                                body.label[k] + " = " + std::to_string(v[k]) +
                                    " m is not a plausible coordinate (beyond 1000 m)");
    }
  }
  const double norm = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
  if (std::abs(norm - 1.0) > kQuaternionLengthTolerance) {
    throw InputError::at_line(in.path(), in.line(),
                              "rigid body '" + body.name + "' rotation quaternion has length " +
                                  std::to_string(norm) + ", expected 1");
  }
  s.valid = true;
  s.qx = v[0] / norm;
  s.qy = v[1] / norm;
  s.qz = v[2] / norm;
  s.qw = v[3] / norm;
  s.x_m = v[4];
  s.y_m = v[5];
  s.z_m = v[6];
  return s;
}

/// Checks the row's length and that fields beyond the header are empty (trailing commas).
void require_row_width(const io::CsvReader& in, const Row& row, std::size_t width) {
  if (row.size() < width) {
    throw InputError::at_line(in.path(), in.line(),
                              "row has " + std::to_string(row.size()) + " fields, the header " +
                                  std::to_string(width) + " (row cut short?)");
  }
  for (std::size_t c = width; c < row.size(); ++c) {
    if (!io::trimmed(row[c]).empty()) {
      throw InputError::at_line(in.path(), in.line(),
                                "field " + std::to_string(c + 1) + " lies beyond the header's " +
                                    std::to_string(width) + " columns");
    }
  }
}

}  // namespace

namespace track {

MotiveFrameReader::MotiveFrameReader(const std::string& path)
    : MotiveFrameReader(io::CsvReader(path)) {}

MotiveFrameReader::MotiveFrameReader(io::CsvReader&& in, bool live)
    : in_(std::move(in)), live_(live) {
  const std::string& path = in_.path();
  const Header h = read_header(in_);
  require_header_rows(h, path);
  const std::map<std::string, std::string> settings = settings_of(h.settings);
  metres_per_unit_ = metres_per_unit(settings, path, h.settings.line);
  require_quaternions(settings, path, h.settings.line);

  width_ = 2;
  for (const HeaderRow* r : {&h.type, &h.name, &h.group, &h.frame})
    width_ = std::max(width_, used_width(r->fields));
  columns_ = locate_bodies(h, width_, path);

  take_.source_file = path;
  take_.name_row_line = h.name.line;
  if (const auto it = settings.find("Take Name"); it != settings.end())
    take_.take_name = it->second;
  if (const auto it = settings.find("Export Frame Rate"); it != settings.end()) {
    double hz = 0.0;
    if (io::parse_finite(it->second, hz) && hz > 0.0) take_.export_frame_rate_hz = hz;
  }
  for (const BodyColumns& c : columns_) take_.bodies.push_back(TrackedBody{c.name, c.id, {}});
}

MotiveFrameReader::~MotiveFrameReader() = default;

bool MotiveFrameReader::next(std::vector<TrackedSample>& frame) {
  while (in_.next(row_)) {
    if (is_blank(row_)) continue;
    require_row_width(in_, row_, width_);
    const long number = in_.integer(row_[0], "frame number");
    const double t_s = in_.number(row_[1], "time");
    if (!live_ && frames_ > 0 && number <= previous_frame_) {
      throw InputError::at_line(in_.path(), in_.line(),
                                "frame number " + std::to_string(number) +
                                    " does not increase (previous " +
                                    std::to_string(previous_frame_) + ")");
    }
    if (!live_ && frames_ > 0 && !(t_s > previous_t_s_)) {
      throw InputError::at_line(in_.path(), in_.line(),
                                "time " + row_[1] + " s does not increase (previous frame at " +
                                    std::to_string(previous_t_s_) + " s)");
    }
    frame.resize(columns_.size());
    for (std::size_t b = 0; b < columns_.size(); ++b) {
      frame[b] = read_sample(in_, row_, columns_[b], metres_per_unit_);
      frame[b].frame = number;
      frame[b].t_s = t_s;
    }
    previous_frame_ = number;
    previous_t_s_ = t_s;
    ++frames_;
    return true;
  }
  if (live_) return false;
  if (frames_ == 0)
    throw InputError::at_line(in_.path(), in_.line(), "no data rows after the 'Frame' header row");
  in_.require_final_line_break();
  return false;
}

double MotiveFrameReader::fraction_read() const { return in_.fraction_read(); }

}  // namespace track

}  // namespace foresight
