#pragma once
/// \file Reading an input that is still being written: a pipe or FIFO a tracking bridge writes
/// to, or a file a recorder appends to (tail-follow).
#include <atomic>

namespace foresight {

/// How an input is followed instead of read to its current end.
struct FollowInput {
  /// A regular file ends when it has not grown for this long after its end was reached (a
  /// recorder that stopped); a pipe or FIFO ends when its writer closes it, however long it is
  /// silent meanwhile.
  double quiet_s = 5.0;
  /// When set and true, the input ends at once (checked at least every 50 ms while waiting).
  const std::atomic<bool>* stop = nullptr;
};

}  // namespace foresight
