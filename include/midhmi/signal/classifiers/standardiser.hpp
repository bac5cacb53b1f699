#pragma once
// z-scoring of feature vectors: z_j = (x_j - mean_j) / scale_j, with the
// mean and the population standard deviation (divisor n) of each feature
// estimated on the training set only, then applied unchanged to every later
// vector, so that nothing about the test data leaks into the model.
// A feature that is constant on the training set (its deviation at most
// 10 eps max|x_j|, i.e. zero up to rounding) keeps scale 1: it is centred,
// not blown up.
#include <Eigen/Core>

namespace midhmi::signal {

/// z-scoring of feature vectors with statistics of the training set (population std; constant features keep scale 1).
class Standardiser {
 public:
  /// Estimates mean and scale on the rows of X (n x d). InputError for no
  /// rows or a non-finite value.
  void fit(const Eigen::MatrixXd& X);

  /// fit() has succeeded.
  bool fitted() const noexcept { return mean_.size() > 0; }
  /// ConfigError before fit or for the wrong dimension.
  Eigen::VectorXd transform(const Eigen::VectorXd& x) const;
  /// transform for every row of X.
  Eigen::MatrixXd transform_rows(const Eigen::MatrixXd& X) const;
  /// transform_rows into X itself, the same values without a second matrix.
  void transform_rows_in_place(Eigen::MatrixXd& X) const;

  /// Per feature.
  const Eigen::VectorXd& mean() const noexcept { return mean_; }
  /// Per feature: the population standard deviation, or 1 for a constant feature.
  const Eigen::VectorXd& scale() const noexcept { return scale_; }

 private:
  void check_dimension(Eigen::Index d) const;

  Eigen::VectorXd mean_, scale_;
};

}  // namespace midhmi::signal
