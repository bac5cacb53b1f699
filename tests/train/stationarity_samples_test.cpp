// The stationarity MLP's samples kept as their IMU readings: a sample's 36
// inputs are the contract's order of its six readings, and the same values
// whether the readings are in memory or in a scratch file, read in order
// (a block at a time) or in training order (six readings a sample).
#include <gtest/gtest.h>

#include <random>

#include "midhmi/train/trainer.hpp"
#include "midhmi_test.hpp"

namespace midhmi::train {
namespace {

StationaritySamples samples_in_memory(Eigen::Index readings) {
  StationaritySamples s;
  s.imu.resize(6, readings);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0, 3);
  for (Eigen::Index i = 0; i < s.imu.size(); ++i) s.imu.data()[i] = n(rng);
  for (Eigen::Index k = 5; k < readings; ++k) {
    s.newest.push_back(k);
    s.y.push_back(int(k % 2));
  }
  return s;
}

TEST(SampleInputs, AreTheContractsOrderOfTheSixReadings) {
  const StationaritySamples s = samples_in_memory(20);
  SampleInputs in(s, true);
  Eigen::VectorXd x(36);
  in.input(3, x);  // newest reading 8
  for (int j = 0; j < 6; ++j) {
    EXPECT_EQ(x.segment<3>(6 * j), s.imu.col(8 - j).head<3>()) << j;      // a(k - j)
    EXPECT_EQ(x.segment<3>(6 * j + 3), s.imu.col(8 - j).tail<3>()) << j;  // w(k - j)
  }
}

TEST(SampleInputs, FromAScratchFileInAnyOrderTheyAreTheSame) {
  const Eigen::Index readings = 3 * SampleInputs::kBlock + 17;  // blocks and a short last one
  const StationaritySamples mem = samples_in_memory(readings);
  test::TempDir dir("stationarity_samples");
  auto file = std::make_shared<ScratchFile>(dir.path());
  file->append(std::vector<float>(5, 1.0f).data(), 5);  // something before: the offset counts
  StationaritySamples spilled = mem;
  spilled.imu.resize(0, 0);
  spilled.offset = file->append(mem.imu.data(), std::size_t(mem.imu.size()));
  spilled.file = file;
  spilled.file_readings = readings;
  ASSERT_EQ(spilled.readings(), mem.readings());

  SampleInputs a(mem, true), in_order(spilled, true), shuffled(spilled, false);
  Eigen::VectorXd x(36), y(36);
  for (std::size_t i = 0; i < mem.size(); ++i) {
    a.input(i, x);
    in_order.input(i, y);
    ASSERT_EQ(x, y) << i;
  }
  std::vector<std::size_t> order(mem.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), std::mt19937_64(3));
  Eigen::VectorXf xf(36), yf(36);
  for (const std::size_t i : order) {
    a.input(i, xf);
    shuffled.input(i, yf);
    ASSERT_EQ(xf, yf) << i;
  }
}

}  // namespace
}  // namespace midhmi::train
