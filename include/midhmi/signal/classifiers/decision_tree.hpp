#pragma once
// A CART classification tree: binary splits "x[feature] <= threshold goes
// left", each chosen to minimise the children's sample-weighted Gini
// impurity, G = 1 - sum_k p_k^2. Thresholds lie halfway between
// neighbouring distinct training values of the feature.
//
// A node becomes a leaf when it is pure, when it is at max_depth, when it
// has fewer than 2 * min_samples_leaf samples, or when no split leaves
// min_samples_leaf samples on both sides. Otherwise it is split by the best
// split found, even one that does not lower the impurity (a first split of
// an XOR problem gains nothing, the second everything).
//
// Among equally good splits (to rounding) the first one examined wins:
// features in index order, thresholds in increasing order. With
// max_features < d (the random forest's feature subsets), each node
// examines the features in an order drawn from `seed`, and stops after
// max_features of them if it has found a valid split by then, or goes on
// until it finds one.
//
// Each node keeps the class frequencies of its training samples;
// predict_proba is the reached leaf's, predict its most frequent class
// (lower index on ties).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "midhmi/signal/classifiers/classifier.hpp"

namespace midhmi::signal {

/// A CART classification tree (Gini impurity), deterministic given its seed.
class DecisionTree final : public Classifier {
 public:
  /// Growth limits and the feature subsets (the random forest's).
  struct Params {
    std::optional<int> max_depth = std::nullopt;     ///< the root is depth 0; nullopt: no limit
    int min_samples_leaf = 1;         ///< >= 1
    std::optional<int> max_features = std::nullopt;  ///< features examined per split; nullopt: all
    std::uint64_t seed = 0;           ///< draws the feature order when max_features < d
  };

  /// One node of the fitted tree.
  struct Node {
    int feature = -1;        ///< -1 for a leaf
    double threshold = 0.0;  ///< x[feature] <= threshold goes to `left`
    /// Children's indices into nodes() (-1 for a leaf).
    ///@{
    int left = -1, right = -1;
    ///@}
    /// The root is 0.
    int depth = 0;
    int n_samples = 0;       ///< training samples (with repeats) that reach the node
    Eigen::VectorXd proba;   ///< their class frequencies
    /// Feature < 0.
    bool is_leaf() const noexcept { return feature < 0; }
  };

  DecisionTree() : DecisionTree(Params{}) {}
  /// ConfigError for max_depth < 0, min_samples_leaf < 1, max_features < 1.
  explicit DecisionTree(const Params& p);

  void fit(const Eigen::MatrixXd& X, const std::vector<int>& y, int n_classes) override;
  /// Fits on the rows of X listed in `rows`, which may repeat (a bootstrap
  /// sample counts a row as often as it was drawn). ConfigError for an
  /// empty list or a row outside X.
  void fit_rows(const Eigen::MatrixXd& X, const std::vector<int>& y, int n_classes, const std::vector<int>& rows);
  int predict(const Eigen::VectorXd& x) const override;
  Eigen::VectorXd predict_proba(const Eigen::VectorXd& x) const override;
  std::string_view name() const noexcept override { return "DT"; }

  /// As constructed.
  const Params& params() const noexcept { return p_; }
  /// Node 0 is the root; children come after their parent.
  const std::vector<Node>& nodes() const noexcept { return nodes_; }
  /// The deepest leaf's depth (0 for a single leaf).
  int depth() const noexcept;
  /// Leaves of the fitted tree.
  int n_leaves() const noexcept;

 private:
  const Node& leaf(const Eigen::VectorXd& x) const;

  Params p_;
  std::vector<Node> nodes_;
};

}  // namespace midhmi::signal
