// ColumnStreamSum against Eigen's own rowwise().sum(), bit for bit: random
// values (which show any change in the order of the additions) for every
// column count up to past two groups of four and a few long ones, and for
// row counts on both sides of the SIMD packet, 36 (the stationarity MLP's
// inputs) among them.
#include "midhmi/train/column_stream_sum.hpp"

#include <gtest/gtest.h>

#include <random>

namespace midhmi::train {
namespace {

Eigen::MatrixXd random_matrix(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.3, 2.0);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = n(rng);
  return m;
}

Eigen::VectorXd streamed(const Eigen::MatrixXd& m) {
  ColumnStreamSum s(m.rows(), m.cols());
  for (Eigen::Index j = 0; j < m.cols(); ++j) s.add(m.col(j));
  return s.sums();
}

TEST(ColumnStreamSum, AddsAsEigenDoesBitForBit) {
  std::mt19937_64 rng(3);
  for (const Eigen::Index rows : {1, 3, 4, 7, 8, 9, 16, 17, 36})
    for (Eigen::Index cols = 1; cols <= 23; ++cols) {
      const Eigen::MatrixXd m = random_matrix(rows, cols, rng);
      const Eigen::VectorXd eigen = m.rowwise().sum();
      ASSERT_TRUE(streamed(m).cwiseEqual(eigen).all()) << rows << " x " << cols;
    }
  for (const Eigen::Index cols : {1000, 4097, 100003}) {
    const Eigen::MatrixXd m = random_matrix(36, cols, rng);
    const Eigen::VectorXd eigen = m.rowwise().sum();
    ASSERT_TRUE(streamed(m).cwiseEqual(eigen).all()) << "36 x " << cols;
  }
}

TEST(ColumnStreamSum, TheOrderMatters) {
  // Values whose sum depends on the order (1 + 1e17 rounds to 1e17): a
  // plain left-to-right sum would not pass the test above, so it tests something.
  Eigen::MatrixXd m(8, 6);
  for (Eigen::Index r = 0; r < 8; ++r) m.row(r) << 0, 1, 1e17, -1e17, 1, 0;
  const Eigen::VectorXd eigen = m.rowwise().sum();
  double in_order = 0;
  for (Eigen::Index j = 0; j < 6; ++j) in_order += m(0, j);
  EXPECT_TRUE(streamed(m).cwiseEqual(eigen).all());
  if (ColumnStreamSum::packet_rows(8) == 8) {
    EXPECT_EQ(eigen[0], 0.0);  // 0 + ((1 + 1e17) + (-1e17 + 1)) + 0
    EXPECT_EQ(in_order, 1.0);
  }
}

TEST(ColumnStreamSum, RefusesAColumnOfTheWrongSizeOrTooMany) {
  ColumnStreamSum s(3, 1);
  EXPECT_THROW(s.sums(), ConfigError);
  EXPECT_THROW(s.add(Eigen::Vector2d(1, 2)), ConfigError);
  s.add(Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(s.sums(), Eigen::Vector3d(1, 2, 3));
  EXPECT_THROW(s.add(Eigen::Vector3d(1, 2, 3)), ConfigError);
}

}  // namespace
}  // namespace midhmi::train
