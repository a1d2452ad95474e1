// `foresight track`: read a tracking export, list its bodies, convert one to a plain pose CSV.
#include <cstddef>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli/verbs.hpp"
#include "foresight/core/error.hpp"
#include "foresight/track/floor_track.hpp"
#include "foresight/track/pose_csv.hpp"
#include "io/atomic_file.hpp"

namespace foresight::cli {
namespace {
namespace track_verb {

struct TrackOptions {
  std::string tracking;
  std::string body;
  std::string up = "y";
  std::string out;
  CommonOptions common;
};

/// The `bodies` entry of one body: frame counts and the time span of its tracked frames
/// (null when it was never tracked).
nlohmann::json body_summary(const TrackedBody& body) {
  nlohmann::json j{{"name", body.name},
                   {"frames", body.samples.size()},
                   {"valid_frames", body.valid_count()},
                   {"t_start_s", nullptr},
                   {"t_end_s", nullptr}};
  for (const TrackedSample& s : body.samples) {
    if (!s.valid) continue;
    if (j["t_start_s"].is_null()) j["t_start_s"] = s.t_s;
    j["t_end_s"] = s.t_s;
  }
  return j;
}

std::string span_text(const nlohmann::json& t) {
  if (t.is_null()) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << t.get<double>();
  return s.str();
}

/// The human-readable listing printed without --json.
std::string table(const MotiveTake& take, const nlohmann::json& bodies) {
  std::ostringstream s;
  s << take.source_file << ": take '" << take.take_name << "', " << take.export_frame_rate_hz
    << " Hz, " << bodies.size() << " rigid bod" << (bodies.size() == 1 ? "y" : "ies") << "\n";
  s << std::left << std::setw(20) << "name" << std::right << std::setw(8) << "frames"
    << std::setw(8) << "valid" << std::setw(12) << "t_start_s" << std::setw(12) << "t_end_s"
    << "\n";
  for (const nlohmann::json& b : bodies) {
    s << std::left << std::setw(20) << b["name"].get<std::string>() << std::right << std::setw(8)
      << b["frames"].get<std::size_t>() << std::setw(8) << b["valid_frames"].get<std::size_t>()
      << std::setw(12) << span_text(b["t_start_s"]) << std::setw(12) << span_text(b["t_end_s"])
      << "\n";
  }
  return s.str();
}

void run_track(const TrackOptions& o) {
  if (!o.out.empty() && o.body.empty())
    throw InputError("track: --out needs --body NAME (run without --out to list the bodies)");
  if (!o.out.empty()) require_writable(o.out);
  const UpAxis up = parse_up_axis(o.up);
  const MotiveTake take = read_motive_csv(o.tracking);

  nlohmann::json result{{"source_file", take.source_file},
                        {"take_name", take.take_name},
                        {"export_frame_rate_hz", take.export_frame_rate_hz},
                        {"bodies", nlohmann::json::array()}};
  for (const TrackedBody& b : take.bodies) result["bodies"].push_back(body_summary(b));

  std::string written;
  if (!o.body.empty()) {
    const TrackedBody& body = find_body(take, o.body);
    if (!o.out.empty()) {
      const FloorTrack track = to_floor_track(body, up);
      write_file_atomically(o.out, format_pose_csv(track));
      result["body"] = body.name;
      result["up"] = o.up;
      result["out"] = o.out;
      result["rows"] = track.valid_count();
      written = "wrote " + std::to_string(track.valid_count()) + " poses of '" + body.name +
                "' (of " + std::to_string(track.size()) + " frames) to " + o.out + "\n";
    }
  }
  if (o.common.json) {
    std::cout << result.dump() << "\n";
  } else {
    std::cout << table(take, result["bodies"]) << written;
  }
}

void add_track_verb(CLI::App& app) {
  auto [cmd, options] = add_verb<TrackOptions>(
      app, "track", "Read a tracking export, list its rigid bodies, convert one to a pose CSV",
      run_track);
  cmd->add_option("--tracking", options->tracking, "OptiTrack Motive CSV export")->required();
  cmd->add_option("--body", options->body, "Rigid body to convert (by its Name)");
  cmd->add_option("--up", options->up, "Motive's up axis: y (Motive default) or z")
      ->check(CLI::IsMember({"y", "z"}))
      ->capture_default_str();
  cmd->add_option("--out", options->out,
                  "Write the body's floor poses here as t_s,x_m,y_m,theta_rad (needs --body)");
  add_json_option(*cmd, options->common.json);
}

const bool kRegistered = register_verb(30, add_track_verb);

}  // namespace track_verb
}  // namespace

}  // namespace foresight::cli
