#pragma once
// Ridge regression, the classical regressor beside the force network
// (docs/baselines.md): features z-scored on the training set
// (Standardiser), the target centred, and
//   w = (Z^T Z + alpha I)^-1 Z^T (y - mean y),   y_hat = mean y + w . z,
// scikit-learn's Ridge(alpha) on standardised features.
#include <Eigen/Core>

#include "midhmi/signal/classifiers/standardiser.hpp"

namespace midhmi::signal {

/// Ridge regression on z-scored features, the classical regressor beside
/// MCF-Net (LibEMG's regression baselines).
class RidgeRegression {
 public:
  /// ConfigError for alpha < 0 or not finite.
  explicit RidgeRegression(double alpha = 1.0);

  /// X: n x d, y: n. ConfigError for sizes that differ, InputError for no
  /// rows or a non-finite value.
  void fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y);
  /// ConfigError before fit or for the wrong dimension.
  double predict(const Eigen::VectorXd& x) const;
  /// predict() of each row of X.
  Eigen::VectorXd predict_rows(const Eigen::MatrixXd& X) const;

  const Eigen::VectorXd& coefficients() const noexcept { return w_; }  ///< on the z-scores
  /// The prediction at the features' means.
  double intercept() const noexcept { return b_; }

 private:
  double alpha_;
  Standardiser standardiser_;
  Eigen::VectorXd w_;
  double b_ = 0;
};

}  // namespace midhmi::signal
