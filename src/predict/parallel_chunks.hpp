#pragma once
// Rollouts shared out among threads: the rollouts [0, count) in chunks of `chunk`, each thread
// taking the next chunk when it is done with its last, so a thread on a slower (or busier) core
// takes fewer. Which thread runs a chunk never changes a result: rollout i draws from stream i
// and writes slot i.
#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <vector>

#include "foresight/core/cancel.hpp"

namespace foresight {

/// Rollouts a lone thread runs between two looks at a cancel flag (eight chunks of the
/// simulator's eight lanes).
inline constexpr int kCancelChunk = 64;

/// Calls run(worker, begin, end) for consecutive chunks covering [0, count), on `threads`
/// threads (the calling thread alone when threads == 1), with worker in [0, threads) naming the
/// thread (for state a thread keeps from chunk to chunk). If calls throw, the exception of the
/// chunk that starts first is rethrown once all threads have stopped; no chunk starts after a
/// throw. With a `cancel` flag, each chunk starts only while it is not set, on one thread too
/// (whose chunks are then at least kCancelChunk long), and Cancelled is thrown once a set flag
/// has stopped them.
template <class Run>
void run_in_chunks(int count, int chunk, int threads, const Run& run,
                   const std::atomic<bool>* cancel = nullptr) {
  if (threads <= 1 && cancel != nullptr) {
    const int step = std::max(chunk, kCancelChunk);
    for (int begin = 0; begin < count; begin += step) {
      throw_if_cancelled(cancel);
      run(0, begin, std::min(count, begin + step));
    }
    return;
  }
  if (threads <= 1 || count <= chunk) {
    throw_if_cancelled(cancel);
    run(0, 0, count);
    return;
  }
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>((count + chunk - 1) / chunk));
  const auto work = [&](int worker) {
    for (;;) {
      const int begin = next.fetch_add(chunk, std::memory_order_relaxed);
      if (begin >= count || failed.load(std::memory_order_relaxed)) return;
      try {
        throw_if_cancelled(cancel);
        run(worker, begin, std::min(count, begin + chunk));
      } catch (...) {
        errors[static_cast<std::size_t>(begin / chunk)] = std::current_exception();
        failed.store(true, std::memory_order_relaxed);
      }
    }
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(work, t);
  work(0);
  for (std::thread& w : workers) w.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace foresight
