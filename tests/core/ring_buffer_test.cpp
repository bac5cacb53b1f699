#include "midhmi/core/ring_buffer.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>

#include "allocation_counter.hpp"

MIDHMI_DEFINE_ALLOCATION_COUNTER

namespace midhmi {
namespace {

TEST(RingBuffer, IsAFifoOfItsCapacity) {
  RingBuffer<int> r(3);
  EXPECT_TRUE(r.empty());
  r.push_back(1);
  r.push_back(2);
  EXPECT_EQ(r.size(), 2u);
  EXPECT_EQ(r.front(), 1);
  EXPECT_EQ(r.back(), 2);
  r.pop_front();
  EXPECT_EQ(r.front(), 2);
  r.push_back(3);
  r.push_back(4);
  EXPECT_TRUE(r.full());
  EXPECT_EQ(r[0], 2);
  EXPECT_EQ(r[1], 3);
  EXPECT_EQ(r[2], 4);
  EXPECT_EQ(r.from_back(0), 4);
  EXPECT_EQ(r.from_back(2), 2);
  EXPECT_EQ(r.overwritten(), 0);
}

TEST(RingBuffer, AFullBufferOverwritesTheOldestAndCountsIt) {
  RingBuffer<int> r(2);
  for (int v : {1, 2, 3, 4, 5}) r.push_back(v);
  EXPECT_EQ(r.size(), 2u);
  EXPECT_EQ(r.front(), 4);
  EXPECT_EQ(r.back(), 5);
  EXPECT_EQ(r.overwritten(), 3);
}

TEST(RingBuffer, AbsoluteIndicesFollowThePushes) {
  RingBuffer<int> r(4);
  for (int v = 0; v < 10; ++v) r.push_back(100 + v);
  EXPECT_EQ(r.next_index(), 10);
  EXPECT_EQ(r.first_index(), 6);
  EXPECT_FALSE(r.holds(5));
  EXPECT_TRUE(r.holds(6));
  EXPECT_TRUE(r.holds(9));
  EXPECT_FALSE(r.holds(10));
  for (long i = 6; i < 10; ++i) EXPECT_EQ(r.at_index(i), 100 + i);
  r.pop_front();
  EXPECT_EQ(r.first_index(), 7);
  r.clear();
  EXPECT_EQ(r.first_index(), 10);  // clear keeps counting
  r.reset();
  EXPECT_EQ(r.next_index(), 0);
}

TEST(RingBuffer, SlotsKeepThePrototypesStorageAndPushesDoNotAllocate) {
  RingBuffer<Eigen::VectorXf> r(8, Eigen::VectorXf::Zero(64));
  for (std::size_t i = 0; i < r.capacity(); ++i) EXPECT_EQ(r[0].size(), 64);
  Eigen::VectorXf x = Eigen::VectorXf::Constant(64, 2.0f);
  if (!MIDHMI_FULL_ALLOCATION_COUNT) GTEST_SKIP() << "allocations are not counted under AddressSanitizer";
  test::AllocationCounter count;
  for (int k = 0; k < 100; ++k) {
    r.push_back() = x;
    if (k % 3 == 0) r.pop_front();
  }
  EXPECT_EQ(count.count(), 0);
  EXPECT_EQ(r.back()[63], 2.0f);
}

TEST(RingBuffer, CapacityZeroMeansOne) {
  RingBuffer<int> r(0);
  EXPECT_EQ(r.capacity(), 1u);
  r.push_back(7);
  r.push_back(8);
  EXPECT_EQ(r.front(), 8);
}

}  // namespace
}  // namespace midhmi
