// Rollouts shared out among threads in chunks (predict/parallel_chunks.hpp).
#include "predict/parallel_chunks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace foresight {
namespace {

TEST(RunInChunks, CoversEveryRolloutOnceInWholeChunks) {
  for (int threads : {1, 2, 3, 8})
    for (int chunk : {1, 2, 5})
      for (int count : {1, 2, 7, 100, 101}) {
        std::vector<std::atomic<int>> runs(static_cast<std::size_t>(count));
        std::atomic<int> bad_chunks{0};
        run_in_chunks(count, chunk, threads, [&](int worker, int begin, int end) {
          if (worker < 0 || worker >= std::max(1, threads)) ++bad_chunks;
          if (!(begin >= 0 && end <= count && begin < end &&
                (end - begin == chunk || end == count)))
            ++bad_chunks;
          if (threads > 1 && count > chunk && (begin % chunk != 0 || end - begin > chunk))
            ++bad_chunks;
          for (int i = begin; i < end; ++i) ++runs[static_cast<std::size_t>(i)];
        });
        EXPECT_EQ(bad_chunks, 0) << threads << " threads, chunks of " << chunk << ", " << count;
        for (int i = 0; i < count; ++i)
          ASSERT_EQ(runs[static_cast<std::size_t>(i)], 1)
              << "rollout " << i << ": " << threads << " threads, chunks of " << chunk;
      }
}

TEST(RunInChunks, AThreadThatIsHeldUpTakesFewerChunks) {
  // The first chunk holds its thread up until the other thread has run all the others (or 10 s
  // have passed): with a fixed split the held thread would still owe half of the work.
  std::mutex m;
  std::set<std::thread::id> ids;
  std::atomic<int> done{0};
  int done_while_held = -1;
  run_in_chunks(40, 2, 2, [&](int, int begin, int end) {
    {
      std::lock_guard<std::mutex> lock(m);
      ids.insert(std::this_thread::get_id());
    }
    if (begin == 0) {
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      while (done < 19 && std::chrono::steady_clock::now() < until)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      done_while_held = done;
    }
    done += (end - begin) / 2;
  });
  EXPECT_EQ(done_while_held, 19);
  EXPECT_EQ(done, 20);
  EXPECT_EQ(ids.size(), 2u);
}

TEST(RunInChunks, RethrowsTheErrorOfTheFirstFailingChunk) {
  for (int threads : {1, 2, 4}) {
    try {
      run_in_chunks(50, 2, threads, [&](int, int begin, int end) {
        for (int i = begin; i < end; ++i)
          if (i == 13 || i == 30) throw std::runtime_error("rollout " + std::to_string(i));
      });
      ADD_FAILURE() << "no exception with " << threads << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "rollout 13") << threads << " threads";
    }
  }
}

// Issue 29: a set cancel flag stops the chunks (on one thread too, which then runs them in
// chunks too) and throws Cancelled; an unset one changes nothing.
TEST(RunInChunks, ACancelFlagStopsTheChunksAndThrowsCancelled) {
  for (int threads : {1, 2, 3}) {
    std::atomic<bool> cancel{false};
    std::atomic<int> rollouts{0};
    run_in_chunks(
        1000, 8, threads, [&](int, int begin, int end) { rollouts += end - begin; }, &cancel);
    EXPECT_EQ(rollouts, 1000) << threads;
    rollouts = 0;
    // Set inside the first chunk: it ends, no other starts after the flag is seen.
    EXPECT_THROW(run_in_chunks(
                     1000000, 8, threads,
                     [&](int, int begin, int end) {
                       rollouts += end - begin;
                       cancel = true;
                     },
                     &cancel),
                 Cancelled)
        << threads;
    EXPECT_LE(rollouts, threads * kCancelChunk) << threads;
    rollouts = 0;
    EXPECT_THROW(
        run_in_chunks(
            10, 8, threads, [&](int, int begin, int end) { rollouts += end - begin; }, &cancel),
        Cancelled);
    EXPECT_EQ(rollouts, 0);
  }
}

}  // namespace
}  // namespace foresight
