#include "midhmi/core/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdint>
#include <thread>
#include <vector>

#include "allocation_counter.hpp"  // defined once per test binary, in ring_buffer_test.cpp

namespace midhmi {
namespace {

TEST(SpscRing, IsAFifoThatRefusesWhenFull) {
  SpscRing<int> r(2);
  EXPECT_TRUE(r.empty());
  EXPECT_EQ(r.front(), nullptr);
  *r.try_slot() = 1;
  r.publish();
  *r.try_slot() = 2;
  r.publish();
  EXPECT_EQ(r.try_slot(), nullptr) << "full: never overwrites";
  EXPECT_EQ(r.size(), 2u);
  EXPECT_EQ(*r.front(), 1);
  r.pop();
  EXPECT_EQ(*r.front(), 2);
  *r.try_slot() = 3;
  r.publish();
  r.pop();
  EXPECT_EQ(*r.front(), 3);
  r.pop();
  EXPECT_TRUE(r.empty());
  EXPECT_EQ(r.produced(), 3u);
  EXPECT_EQ(r.consumed(), 3u);
}

TEST(SpscRing, ASlotIsInvisibleUntilPublished) {
  SpscRing<int> r(4);
  *r.try_slot() = 5;
  EXPECT_EQ(r.front(), nullptr);
  EXPECT_EQ(r.try_slot(), r.try_slot()) << "the same slot until it is published";
  r.publish();
  ASSERT_NE(r.front(), nullptr);
  EXPECT_EQ(*r.front(), 5);
}

TEST(SpscRing, CapacityZeroMeansOne) {
  SpscRing<int> r(0);
  EXPECT_EQ(r.capacity(), 1u);
  ASSERT_NE(r.try_slot(), nullptr);
  r.publish();
  EXPECT_EQ(r.try_slot(), nullptr);
}

// Two threads, a small ring: every value arrives once, in order, whole
// (a slot of 16 equal numbers is never seen half written).
TEST(SpscRing, TwoThreadsPassEveryValueInOrderAndWhole) {
  constexpr std::uint64_t kN = 200000;
  SpscRing<std::vector<std::uint64_t>> r(7, std::vector<std::uint64_t>(16));
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kN; ++i) {
      std::vector<std::uint64_t>* s;
      while ((s = r.try_slot()) == nullptr) std::this_thread::yield();
      for (auto& v : *s) v = i;
      r.publish();
    }
  });
  std::uint64_t next = 0, torn = 0;
  while (next < kN) {
    const std::vector<std::uint64_t>* s = r.front();
    if (s == nullptr) {
      std::this_thread::yield();
      continue;
    }
    for (auto v : *s) torn += v != next;
    ASSERT_EQ((*s)[0], next);
    r.pop();
    ++next;
  }
  producer.join();
  EXPECT_EQ(torn, 0u);
  EXPECT_TRUE(r.empty());
  EXPECT_EQ(r.produced(), kN);
}

TEST(SpscRing, SlotsKeepThePrototypesStorageAndNeitherSideAllocates) {
  SpscRing<Eigen::VectorXf> r(8, Eigen::VectorXf::Zero(64));
  const Eigen::VectorXf x = Eigen::VectorXf::Constant(64, 2.0f);
  if (!MIDHMI_FULL_ALLOCATION_COUNT) GTEST_SKIP() << "allocations are not counted under AddressSanitizer";
  test::AllocationCounter count;
  float sum = 0;
  for (int k = 0; k < 100; ++k) {
    *r.try_slot() = x;
    r.publish();
    sum += (*r.front())[63];
    r.pop();
  }
  EXPECT_EQ(count.count(), 0);
  EXPECT_EQ(sum, 200.0f);
}

}  // namespace
}  // namespace midhmi
