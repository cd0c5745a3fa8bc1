// Tests of the worker pool shared by kinecal montecarlo and kinecal dataset.
#include "kinecal/base/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

namespace kinecal::base {
namespace {

TEST(ParallelFor, RunsEveryItemOnceOnUpToJobsThreads) {
  for (const int jobs : {1, 2, 3, 8}) {
    std::mutex mutex;
    std::multiset<std::size_t> seen;
    std::set<std::thread::id> threads;
    ParallelFor(50, jobs, [&](std::size_t k) {
      std::lock_guard<std::mutex> lock(mutex);
      seen.insert(k);
      threads.insert(std::this_thread::get_id());
      return true;
    });
    ASSERT_EQ(seen.size(), 50u);
    for (std::size_t k = 0; k < 50; ++k) EXPECT_EQ(seen.count(k), 1u) << k;
    EXPECT_LE(threads.size(), static_cast<std::size_t>(jobs));
  }
}

TEST(ParallelFor, NoItemsNoCalls) {
  int calls = 0;
  ParallelFor(0, 4, [&](std::size_t) {
    ++calls;
    return true;
  });
  EXPECT_EQ(calls, 0);
}

TEST(ParallelFor, AnItemReturningFalseStopsThePool) {
  std::atomic<int> calls{0};
  ParallelFor(1000, 1, [&](std::size_t k) {
    ++calls;
    return k < 9;
  });
  EXPECT_EQ(calls, 10);
}

// An exception stops the pool and is rethrown. With one thread that is exact (items after the
// throwing one never start); with two, the other thread may take items until it sees the stop
// (with trivial items it once took all of them under ASan), so only the rethrow is certain.
TEST(ParallelFor, TheFirstExceptionIsRethrownAfterTheThreadsFinish) {
  std::atomic<int> calls{0};
  auto item = [&](std::size_t k) -> bool {
    ++calls;
    if (k == 3) throw std::runtime_error("item 3");
    return true;
  };
  EXPECT_THROW(ParallelFor(1000, 1, item), std::runtime_error);
  EXPECT_EQ(calls, 4);
  calls = 0;
  try {
    ParallelFor(1000, 2, item);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "item 3");
  }
  EXPECT_GE(calls, 4);  // items 0..3 ran
  EXPECT_LE(calls, 1000);
}

}  // namespace
}  // namespace kinecal::base
