#include "midhmi/signal/classifiers/ridge_regression.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "midhmi/core/error.hpp"

namespace midhmi::signal {

RidgeRegression::RidgeRegression(double alpha) : alpha_(alpha) {
  if (!(alpha >= 0) || !std::isfinite(alpha)) throw ConfigError("ridge: alpha must be finite and >= 0, got " + std::to_string(alpha));
}

void RidgeRegression::fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y) {
  if (X.rows() != y.size())
    throw ConfigError("ridge: " + std::to_string(X.rows()) + " rows of features but " + std::to_string(y.size()) + " targets");
  if (!y.allFinite()) throw InputError("ridge: a target is not finite");
  Standardiser s;
  s.fit(X);  // InputError for no rows or a non-finite feature
  const Eigen::MatrixXd Z = s.transform_rows(X);
  const double mean = y.mean();
  Eigen::MatrixXd A = Z.transpose() * Z;
  A.diagonal().array() += alpha_;
  const Eigen::VectorXd rhs = Z.transpose() * (y.array() - mean).matrix();
  // With alpha > 0 the system is positive definite; alpha = 0 with collinear
  // features takes the least-norm solution.
  const Eigen::VectorXd w = alpha_ > 0 ? Eigen::VectorXd(A.ldlt().solve(rhs)) : Eigen::VectorXd(A.completeOrthogonalDecomposition().solve(rhs));
  standardiser_ = s;
  w_ = w;
  b_ = mean;
}

double RidgeRegression::predict(const Eigen::VectorXd& x) const {
  if (w_.size() == 0) throw ConfigError("ridge: predict before fit");
  return b_ + w_.dot(standardiser_.transform(x));
}

Eigen::VectorXd RidgeRegression::predict_rows(const Eigen::MatrixXd& X) const {
  if (w_.size() == 0) throw ConfigError("ridge: predict before fit");
  return (standardiser_.transform_rows(X) * w_).array() + b_;
}

}  // namespace midhmi::signal
