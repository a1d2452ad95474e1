// `foresight replay`: writes a recorded tracking file to standard output in real time (or
// faster), as a tracking system would stream it, so that `detect --follow` can be tried and
// tested without one.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "cli/verbs.hpp"
#include "foresight/core/error.hpp"
#include "io/csv_reader.hpp"
#include "io/text_input.hpp"
#include "track/track_format.hpp"

namespace foresight::cli {
namespace {
namespace replay_verb {

/// Fastest and slowest replay accepted, as a factor of real time.
constexpr double kMaxRate = 1e6;
constexpr double kMinRate = 1e-6;
/// Longest single sleep: a row due later is waited for in slices, its time kept in seconds (a
/// time point so far ahead would overflow the clock's nanoseconds and be due at once).
constexpr double kSleepSliceS = 1.0;

/// Waits until `due_s` seconds after `start` (any finite or infinite due_s).
void wait_until(std::chrono::steady_clock::time_point start, double due_s) {
  for (;;) {
    const double now_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!(now_s < due_s)) return;
    std::this_thread::sleep_for(
        std::chrono::duration<double>(std::min(due_s - now_s, kSleepSliceS)));
  }
}

struct ReplayOptions {
  std::string tracking;
  double rate = 1.0;
  CommonOptions common;  // --json only, refused: the output is the stream itself
};

void write_line(const std::string& line) {
  std::fwrite(line.data(), 1, line.size(), stdout);
  std::fputc('\n', stdout);
}

void run_replay(const ReplayOptions& o) {
  if (!std::isfinite(o.rate) || !(o.rate >= kMinRate) || o.rate > kMaxRate)
    throw InputError("--rate: must be a positive factor of real time, in [1e-6, 1e6]");
  if (o.common.json) throw InputError("--json: replay writes the tracking stream itself");
  io::TextInput in(o.tracking);
  std::string line;
  if (!in.read_line(line)) throw InputError::in_file(in.name(), "file is empty");
  // The column of each data row's time, and whether the data rows have begun.
  std::size_t time_field = 0;
  bool data = true;
  const TrackFormat format = track_format(line);
  if (format == TrackFormat::motive) {
    time_field = 1;  // Frame, Time (Seconds), ...
    data = false;    // after the 'Frame' header row
  } else if (format == TrackFormat::unknown) {
    throw InputError::at_line(in.name(), 1,
                              "not a tracking file: expected a Motive CSV export, a pose CSV or "
                              "frame lines");
  }
  write_line(line);
  std::vector<std::string> fields;
  bool timed = false;
  double first_t_s = 0.0;
  std::chrono::steady_clock::time_point start;
  while (in.read_line(line)) {
    io::split_csv_line(line, fields);
    if (!data) {
      data = !fields.empty() && io::trimmed(fields[0]) == "Frame";
      write_line(line);
      continue;
    }
    double t_s = 0.0;
    // A row without a readable time goes out at once, as it is: the reader judges it.
    if (fields.size() > time_field && io::parse_finite(fields[time_field], t_s)) {
      if (!timed) {
        timed = true;
        first_t_s = t_s;
        start = std::chrono::steady_clock::now();
      }
      const double due_s = (t_s - first_t_s) / o.rate;
      if (due_s > std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()) {
        std::fflush(stdout);
        wait_until(start, due_s);
      }
    }
    write_line(line);
  }
  std::fflush(stdout);
}

void add_replay_verb(CLI::App& app) {
  auto [cmd, o] = add_verb<ReplayOptions>(
      app, "replay",
      "write a recorded tracking file to stdout in real time (x --rate), as a tracking system "
      "streams it: pipe it into detect --follow --tracking -",
      run_replay);
  cmd->add_option("--tracking", o->tracking,
                  "Motive CSV export, pose CSV or frame lines ('-': standard input)")
      ->required();
  cmd->add_option("--rate", o->rate, "speed as a factor of real time (2: twice as fast)")
      ->capture_default_str();
  add_json_option(*cmd, o->common.json);
}

const bool kRegistered = register_verb(45, add_replay_verb);

}  // namespace replay_verb
}  // namespace

}  // namespace foresight::cli
