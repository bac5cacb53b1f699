// The thread pool's static partition, its parts on distinct threads, and
// its errors.
#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <thread>

#include "midhmi/core/thread_pool.hpp"

namespace midhmi {
namespace {

TEST(ThreadPool, StaticPartsCoverTheRangeInOrder) {
  for (int parts : {1, 2, 3, 7})
    for (std::ptrdiff_t n : {0, 1, 5, 100, 101}) {
      std::ptrdiff_t next = 10;
      for (int p = 0; p < parts; ++p) {
        const IndexRange r = part_of(10, 10 + n, parts, p);
        EXPECT_EQ(r.begin, next);
        EXPECT_GE(r.size(), n / parts);
        EXPECT_LE(r.size(), n / parts + 1);
        next = r.end;
      }
      EXPECT_EQ(next, 10 + n);
    }
}

TEST(ThreadPool, EachPartRunsOnceOnItsOwnThread) {
  ThreadPool pool(3);
  EXPECT_EQ(pool.size(), 3);
  for (int round = 0; round < 50; ++round) {
    std::vector<std::thread::id> ids(3);
    std::vector<int> runs(3, 0);
    pool.run(3, [&](int p) {
      ids[std::size_t(p)] = std::this_thread::get_id();
      ++runs[std::size_t(p)];
    });
    EXPECT_EQ(runs, std::vector<int>(3, 1));
    EXPECT_EQ(ids[0], std::this_thread::get_id());  // part 0 is the caller's
    EXPECT_EQ(std::set<std::thread::id>(ids.begin(), ids.end()).size(), 3u);
  }
  // Fewer parts than threads: the rest stay idle.
  std::atomic<int> count{0};
  pool.run(2, [&](int) { ++count; });
  EXPECT_EQ(count.load(), 2);
}

TEST(ThreadPool, ParallelForCutsByTheMinimumPart) {
  ThreadPool pool(2);
  EXPECT_EQ(pool.parts_for(100, 256), 1);  // too small to split
  EXPECT_EQ(pool.parts_for(512, 256), 2);
  EXPECT_EQ(pool.parts_for(100000, 256), 2);  // never more parts than threads
  std::vector<long> sums(2, 0);
  pool.parallel_for(0, 1000, 10, [&](int p, IndexRange r) {
    for (std::ptrdiff_t i = r.begin; i < r.end; ++i) sums[std::size_t(p)] += i;
  });
  EXPECT_EQ(sums[0] + sums[1], 999 * 1000 / 2);
  EXPECT_EQ(sums[0], 499 * 500 / 2);  // part 0 is [0, 500)
}

TEST(ThreadPool, AnErrorInAPartReachesTheCaller) {
  ThreadPool pool(2);
  const auto fails_in_part_1 = [](int p) {
    if (p == 1) throw ConfigError("part 1");
  };
  EXPECT_THROW(pool.run(2, fails_in_part_1), ConfigError);
  int ran = 0;
  pool.run(2, [&](int p) { ran += p == 0; });  // still usable
  EXPECT_EQ(ran, 1);
  EXPECT_THROW(ThreadPool(0), ConfigError);
  EXPECT_EQ(serial_pool().size(), 1);
}

}  // namespace
}  // namespace midhmi
