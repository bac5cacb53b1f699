#pragma once
// Any classifier with a Standardiser in front: fit z-scores the training
// set with statistics of that set alone and fits the inner classifier on
// the z-scores; predict z-scores x the same way first. KNN and LDA's ridge
// depend on the features' scales; the trees do not.
#include <memory>

#include "midhmi/signal/classifiers/classifier.hpp"
#include "midhmi/signal/classifiers/standardiser.hpp"

namespace midhmi::signal {

/// A classifier behind a z-scoring of its features, fitted on the training set alone.
class StandardisedClassifier final : public Classifier {
 public:
  /// ConfigError for a null classifier.
  explicit StandardisedClassifier(std::unique_ptr<Classifier> inner);

  void fit(const Eigen::MatrixXd& X, const std::vector<int>& y, int n_classes) override;
  /// fit() when the training set is already z-scored: `z` is
  /// `standardiser.transform_rows(X)` for the X it was fitted on. Several
  /// classifiers on one training set then share one z-scored copy.
  void fit_standardised(const Standardiser& standardiser, const Eigen::MatrixXd& z, const std::vector<int>& y,
                        int n_classes);
  int predict(const Eigen::VectorXd& x) const override;
  Eigen::VectorXd predict_proba(const Eigen::VectorXd& x) const override;
  /// The inner classifier's name.
  std::string_view name() const noexcept override { return inner_->name(); }

  /// The z-scoring fitted with the inner classifier.
  const Standardiser& standardiser() const noexcept { return standardiser_; }
  /// The classifier it wraps.
  const Classifier& inner() const noexcept { return *inner_; }

 private:
  std::unique_ptr<Classifier> inner_;
  Standardiser standardiser_;
};

}  // namespace midhmi::signal
