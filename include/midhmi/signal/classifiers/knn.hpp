#pragma once
// k-nearest neighbours with the Euclidean distance. Fit stores the training
// set; predict takes the k training samples nearest to x and votes.
//
// Ties, both resolved towards lower indices so that a prediction never
// depends on the order of floating-point operations:
// - between neighbours at the same distance: the k nearest are the first k
//   of the training samples ordered by (distance, training row index);
// - between classes with the same number of votes: the lower class index.
//
// predict_proba is the vote share of each class (votes / k).
#include <Eigen/Core>
#include <vector>

#include "midhmi/signal/classifiers/classifier.hpp"

namespace midhmi::signal {

/// k-nearest neighbours (Euclidean), ties broken towards lower indices.
class KnnClassifier final : public Classifier {
 public:
  /// The vote size.
  struct Params {
    int k = 5;  ///< neighbours that vote; 1 <= k <= training samples
  };

  KnnClassifier() : KnnClassifier(Params{}) {}
  /// ConfigError for k < 1.
  explicit KnnClassifier(const Params& p);

  /// ConfigError when k exceeds the number of training samples.
  void fit(const Eigen::MatrixXd& X, const std::vector<int>& y, int n_classes) override;
  int predict(const Eigen::VectorXd& x) const override;
  Eigen::VectorXd predict_proba(const Eigen::VectorXd& x) const override;
  std::string_view name() const noexcept override { return "KNN"; }

  /// The training row indices of the k nearest samples, nearest first.
  std::vector<int> neighbours(const Eigen::VectorXd& x) const;

  /// As constructed.
  const Params& params() const noexcept { return p_; }

 private:
  Eigen::VectorXd votes(const Eigen::VectorXd& x) const;

  Params p_;
  Eigen::MatrixXd samples_;  ///< d x n: one training sample per column
  std::vector<int> labels_;
};

}  // namespace midhmi::signal
