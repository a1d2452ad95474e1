#pragma once
// `foresight detect --follow`: live detection on a stream of tracked frames, every watched body
// at once, a JSON Lines record (or a line of text) as each window closes.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli/detect_shared.hpp"
#include "cli/verbs.hpp"

namespace foresight::cli {

/// The flags of a live run.
struct FollowFlags {
  bool follow = false;
  double quiet_s = 5.0;              ///< a followed file ends after this long without growing
  double lost_after_s = 2.0;         ///< a body is lost after this long without a frame
  std::optional<std::string> serve;  ///< HOST:PORT of the live page (--serve); unset: none
};

/// Adds --follow, --quiet, --lost-after and --serve to `cmd`.
void add_follow_flags(CLI::App& cmd, FollowFlags& flags);

/// What a live run is asked.
struct FollowRun {
  CommonOptions common;
  DetectorFlags detector;
  std::vector<std::string> bodies;  ///< {"all"}: every body of the stream
  std::string tracking;
  std::optional<double> start_s;
  std::optional<double> onset_s;
  FollowFlags follow;
  bool swarm = false;  ///< the bodies are the robots of one swarm (detect_swarm)
  NeighbourModel neighbours = kDefaultNeighbourModel;
};

/// Runs detect --follow: reads the stream until its end, a quiet time (a file) or SIGINT /
/// SIGTERM, printing each window as it closes, bodies lost and found, and a summary. Throws
/// InputError for bad flags or a stream it cannot read (its header, or too many bad lines in a
/// row); a bad line is reported on stderr and skipped. With `swarm`, the named bodies are one
/// swarm's robots (LiveSwarmDetector): the windows of detect --swarm on the same frames. With
/// `follow.serve`, the records also go to a live page (LiveServer), bound before the stream is
/// opened; a bad address or one that cannot be bound is an InputError naming --serve.
void run_follow(const FollowRun& run);

}  // namespace foresight::cli
