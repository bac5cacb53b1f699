#include "midhmi/signal/classifiers/standardiser.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "midhmi/core/error.hpp"

namespace midhmi::signal {

void Standardiser::fit(const Eigen::MatrixXd& X) {
  mean_.resize(0);
  scale_.resize(0);
  if (X.rows() == 0 || X.cols() == 0) throw InputError("Standardiser: no training data");
  for (Eigen::Index j = 0; j < X.cols(); ++j)
    for (Eigen::Index i = 0; i < X.rows(); ++i)
      if (!std::isfinite(X(i, j)))
        throw InputError("Standardiser: non-finite value in sample " + std::to_string(i) + ", feature " +
                         std::to_string(j));
  Eigen::VectorXd mean = X.colwise().mean().transpose();
  Eigen::VectorXd scale(X.cols());
  for (Eigen::Index j = 0; j < X.cols(); ++j) {
    // Two passes: the deviation about the mean, not E[x^2] - E[x]^2, which
    // cancels badly for features far from zero.
    const double sd = std::sqrt((X.col(j).array() - mean[j]).square().mean());
    const double rounding = 10 * std::numeric_limits<double>::epsilon() * X.col(j).cwiseAbs().maxCoeff();
    scale[j] = sd > rounding ? sd : 1.0;
  }
  mean_ = std::move(mean);
  scale_ = std::move(scale);
}

void Standardiser::check_dimension(Eigen::Index d) const {
  if (!fitted()) throw ConfigError("Standardiser: transform before fit");
  if (d != mean_.size())
    throw ConfigError("Standardiser: " + std::to_string(d) + " features; fitted on " + std::to_string(mean_.size()));
}

Eigen::VectorXd Standardiser::transform(const Eigen::VectorXd& x) const {
  check_dimension(x.size());
  return ((x - mean_).array() / scale_.array()).matrix();
}

Eigen::MatrixXd Standardiser::transform_rows(const Eigen::MatrixXd& X) const {
  Eigen::MatrixXd z = X;
  transform_rows_in_place(z);
  return z;
}

void Standardiser::transform_rows_in_place(Eigen::MatrixXd& X) const {
  check_dimension(X.cols());
  X = ((X.rowwise() - mean_.transpose()).array().rowwise() / scale_.transpose().array()).matrix();
}

}  // namespace midhmi::signal
