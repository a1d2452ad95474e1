#pragma once
/// \file Cancelling a long library call: the caller owns a flag (std::atomic<bool>, lock-free, so
/// a signal handler may set it: the CLI's stop_on_interrupt flag, or the Python module's watcher
/// of Ctrl-C) and passes its address; the computation polls it between chunks of work (never in
/// its innermost loops, so that neither bits nor speed change) and, once it is set, stops and
/// throws Cancelled.
#include <atomic>
#include <stdexcept>

namespace foresight {

/// A computation stopped because its cancel flag was set. Not bad input: no result exists.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

/// Throws Cancelled when `flag` is set and true (a null flag never cancels).
inline void throw_if_cancelled(const std::atomic<bool>* flag) {
  if (flag != nullptr && flag->load(std::memory_order_relaxed)) throw Cancelled();
}

}  // namespace foresight
