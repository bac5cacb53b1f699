#pragma once
// Linear discriminant analysis: Gaussian classes with one shared
// covariance. Fit estimates the class means mu_k, the priors pi_k (class
// frequencies) and the pooled within-class covariance
//
//   S = 1/(n - K') sum_k sum_{i in k} (x_i - mu_k)(x_i - mu_k)^T
//
// (K' the number of classes with samples; divisor at least 1). Features
// that are collinear or constant make S singular, so S is regularised
// towards its own average variance before it is inverted:
//
//   S_r = S + ridge * (trace(S) / d) * I       (ridge * I when trace(S) = 0)
//
// which keeps the ridge's meaning independent of the features' units.
// The default ridge, 1e-6, changes no well-posed problem noticeably.
// Each class gets the linear discriminant
//
//   delta_k(x) = w_k . x + b_k,  w_k = S_r^-1 mu_k,
//                                b_k = -1/2 mu_k . S_r^-1 mu_k + log pi_k
//
// predict is the largest delta_k (lower index on ties); predict_proba the
// posterior softmax(delta). A class without training samples has pi_k = 0
// (delta_k = -inf): it is never predicted.
#include <Eigen/Core>

#include "midhmi/signal/classifiers/classifier.hpp"

namespace midhmi::signal {

/// Linear discriminant analysis with a pooled, ridge-regularised covariance.
class LdaClassifier final : public Classifier {
 public:
  /// The regularisation of the pooled covariance.
  struct Params {
    double ridge = 1e-6;  ///< relative to trace(S) / d; >= 0
  };

  LdaClassifier() : LdaClassifier(Params{}) {}
  /// ConfigError for a negative or non-finite ridge.
  explicit LdaClassifier(const Params& p);

  /// InputError when S_r is numerically singular (reciprocal condition
  /// number below 1e-13), which takes ridge = 0 or nearly so.
  void fit(const Eigen::MatrixXd& X, const std::vector<int>& y, int n_classes) override;
  int predict(const Eigen::VectorXd& x) const override;
  Eigen::VectorXd predict_proba(const Eigen::VectorXd& x) const override;
  std::string_view name() const noexcept override { return "LDA"; }

  /// delta_k(x) for every class.
  Eigen::VectorXd discriminants(const Eigen::VectorXd& x) const;

  /// As constructed.
  const Params& params() const noexcept { return p_; }
  /// K x d, row k = w_k^T.
  const Eigen::MatrixXd& coefficients() const noexcept { return w_; }
  /// b_k (-inf for a class without samples).
  const Eigen::VectorXd& intercepts() const noexcept { return b_; }
  /// K x d, row k = mu_k^T (zero for a class without samples).
  const Eigen::MatrixXd& means() const noexcept { return means_; }
  /// pi_k, the class frequencies of the training set.
  const Eigen::VectorXd& priors() const noexcept { return priors_; }
  /// The regularised pooled covariance S_r (d x d).
  const Eigen::MatrixXd& covariance() const noexcept { return cov_; }

 private:
  Params p_;
  Eigen::MatrixXd w_, means_, cov_;
  Eigen::VectorXd b_, priors_;
};

}  // namespace midhmi::signal
