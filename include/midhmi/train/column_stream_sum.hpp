#pragma once
// The row sums of a column-major double matrix whose columns arrive one at
// a time, bit for bit as Eigen 3.4's `M.rowwise().sum()` adds them, so that
// a statistic over samples cut on the fly equals the one over the matrix
// held whole, and the model file stays the same byte for byte.
//
// Eigen assigns the sums a SIMD packet of P rows at a time, then the rows
// past the last whole packet one by one. A row in a packet sums, over n
// columns (PartialReduxEvaluator.h, packetwise_redux_impl):
//
//   s = x0;  s += (x_i + x_i+1) + (x_i+2 + x_i+3)  for i = 1, 5, ... while i < (n-1) & ~3;
//   then s += x_i for the columns left
//
// and a row past the packets adds in order, s = x0 + x1 + ... (the row's
// own redux, which cannot vectorise across a column-major row). P is the
// build's double packet (8 with AVX-512, 4 with AVX, 2 with SSE2; no packet
// rows without vectorisation). tests/train/column_stream_sum_test.cpp holds
// this against Eigen itself for every shape that matters.
#include <Eigen/Core>
#include <array>

#include "midhmi/core/error.hpp"

namespace midhmi::train {

/// Row sums of a rows x cols matrix fed one column at a time, in the order Eigen's rowwise().sum() adds them.
class ColumnStreamSum {
 public:
  ColumnStreamSum(Eigen::Index rows, Eigen::Index cols)
      : cols_(cols), packet_rows_(packet_rows(rows)), size4_(cols > 0 ? (cols - 1) & ~Eigen::Index(3) : 0),
        s_(Eigen::VectorXd::Zero(rows)) {
    for (auto& b : group_) b.resize(packet_rows_);
  }

  /// The rows of Eigen's rowwise reduction of a `rows`-row double matrix that go a packet at a time.
  static Eigen::Index packet_rows(Eigen::Index rows) {
    constexpr int p = Eigen::internal::packet_traits<double>::size;
    if (!Eigen::internal::packet_traits<double>::Vectorizable || p == 1) return 0;
    return rows / p * p;
  }

  /// The next column, in column order.
  void add(const Eigen::Ref<const Eigen::VectorXd>& x) {
    if (x.size() != s_.size() || next_ >= cols_)
      throw ConfigError("ColumnStreamSum: column " + std::to_string(next_) + " of " + std::to_string(x.size()) +
                        " rows for a " + std::to_string(s_.size()) + " x " + std::to_string(cols_) + " matrix");
    const Eigen::Index i = next_++, pr = packet_rows_, rest = s_.size() - pr;
    if (i == 0) {
      s_ = x;
      return;
    }
    s_.tail(rest) += x.tail(rest);
    if (1 + (i - 1) / 4 * 4 < size4_) {  // its group of four starts before (n-1) & ~3
      group_[std::size_t((i - 1) % 4)] = x.head(pr);
      if ((i - 1) % 4 == 3) s_.head(pr).array() += (group_[0] + group_[1]).array() + (group_[2] + group_[3]).array();
    } else {
      s_.head(pr) += x.head(pr);
    }
  }

  /// The sums, once every column is in.
  const Eigen::VectorXd& sums() const {
    if (next_ != cols_)
      throw ConfigError("ColumnStreamSum: " + std::to_string(next_) + " of " + std::to_string(cols_) + " columns added");
    return s_;
  }

 private:
  Eigen::Index cols_, packet_rows_, size4_, next_ = 0;
  Eigen::VectorXd s_;
  std::array<Eigen::VectorXd, 4> group_;
};

}  // namespace midhmi::train
