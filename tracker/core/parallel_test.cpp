#include "tracker/core/parallel.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <atomic>
#include <mutex>
#include <numeric>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace lego {
namespace {

TEST(ParallelRunner, EveryIndexExactlyOnceForAnyRangeAndThreadCount) {
  for (int threads : {1, 2, 3, 7}) {
    const ParallelRunner runner(threads);
    for (auto [begin, end] :
         std::vector<std::pair<int, int>>{{0, 1}, {0, 2}, {5, 6}, {-3, 10}, {0, 1000}}) {
      std::vector<int> hits(end - begin, 0);
      runner.For(begin, end, [&](int b, int e) {
        ASSERT_LE(begin, b);
        ASSERT_LT(b, e);
        ASSERT_LE(e, end);
        for (int i = b; i < e; ++i) ++hits[i - begin];
      });
      for (int i = 0; i < end - begin; ++i)
        EXPECT_EQ(hits[i], 1) << threads << " threads, index " << begin + i;
    }
  }
}

TEST(ParallelRunner, EmptyOrReversedRangeCallsNothing) {
  const ParallelRunner runner(2);
  int calls = 0;
  runner.For(4, 4, [&](int, int) { ++calls; });
  runner.For(4, 1, [&](int, int) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(ParallelRunner, OneThreadOrOneIndexRunsInlineOnTheCaller) {
  const std::thread::id caller = std::this_thread::get_id();
  std::set<std::thread::id> seen;
  const ParallelRunner one(1);
  one.For(0, 100, [&](int, int) { seen.insert(std::this_thread::get_id()); });
  const ParallelRunner many(4);
  many.For(0, 1, [&](int, int) { seen.insert(std::this_thread::get_id()); });
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(*seen.begin(), caller);
}

TEST(ParallelRunner, SumMatchesTheClosedForm) {
  // 1 + 2 + ... + n = n (n + 1) / 2, accumulated per chunk and joined.
  const int n = 100000;
  const ParallelRunner runner(3);
  std::mutex m;
  long long total = 0;
  runner.For(1, n + 1, [&](int b, int e) {
    long long part = 0;
    for (int i = b; i < e; ++i) part += i;
    std::lock_guard<std::mutex> lock(m);
    total += part;
  });
  EXPECT_EQ(total, static_cast<long long>(n) * (n + 1) / 2);
}

TEST(ParallelRunner, AnExceptionInAChunkReachesTheCaller) {
  const ParallelRunner runner(2);
  EXPECT_THROW(runner.For(0, 64,
                          [](int b, int e) {
                            if (b <= 40 && 40 < e) throw std::runtime_error("index 40");
                          }),
               std::runtime_error);
}

TEST(ParallelRunner, ProcessLimitCapsTheRunner) {
  const ParallelRunner runner(8);
  {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    EXPECT_EQ(runner.MaxConcurrency(), 1);
    const std::thread::id caller = std::this_thread::get_id();
    std::atomic<bool> elsewhere{false};
    runner.For(0, 50, [&](int, int) {
      if (std::this_thread::get_id() != caller) elsewhere = true;
    });
    EXPECT_FALSE(elsewhere.load());
  }
  EXPECT_GE(runner.MaxConcurrency(), 1);
}

TEST(ParallelRunner, RefusesAZeroOrNegativeThreadCount) {
  EXPECT_THROW(ParallelRunner(0), std::invalid_argument);
  EXPECT_THROW(ParallelRunner(-2), std::invalid_argument);
  EXPECT_NO_THROW(ParallelRunner(-1));
}

}  // namespace
}  // namespace lego
