#pragma once
// A random forest (Breiman 2001): n_trees CART trees (DecisionTree), each
// fitted on a bootstrap sample of the training set (n rows drawn with
// replacement) and examining a random subset of max_features features at
// every split. predict_proba is the mean of the trees' leaf frequencies
// (soft voting); predict its argmax, lower class index on ties.
//
// Seeded and single-threaded: tree t's bootstrap and feature orders come
// from the library's seeded stream (core/random.hpp) seeded with a mix of
// (seed, t), through integer arithmetic only, so the same seed gives the
// same forest, bit for bit, with any compiler and standard library.
#include <cstdint>
#include <optional>
#include <vector>

#include "midhmi/signal/classifiers/classifier.hpp"
#include "midhmi/signal/classifiers/decision_tree.hpp"

namespace midhmi::signal {

/// A random forest of CART trees on bootstrap samples, bit for bit reproducible from its seed.
class RandomForest final : public Classifier {
 public:
  /// The forest's size, the trees' limits, and the seed.
  struct Params {
    int n_trees = 100;                ///< >= 1
    std::optional<int> max_depth = std::nullopt;     ///< per tree; nullopt: grown until pure
    int min_samples_leaf = 1;         ///< per tree
    std::optional<int> max_features = std::nullopt;  ///< per split; nullopt: floor(sqrt(d)), at least 1
    bool bootstrap = true;            ///< false: every tree sees every row once
    /// Draws the bootstrap samples and the feature subsets.
    std::uint64_t seed = 0;
  };

  RandomForest() : RandomForest(Params{}) {}
  /// ConfigError for n_trees < 1 or a tree parameter DecisionTree rejects.
  explicit RandomForest(const Params& p);

  void fit(const Eigen::MatrixXd& X, const std::vector<int>& y, int n_classes) override;
  int predict(const Eigen::VectorXd& x) const override;
  Eigen::VectorXd predict_proba(const Eigen::VectorXd& x) const override;
  std::string_view name() const noexcept override { return "RF"; }

  /// As constructed.
  const Params& params() const noexcept { return p_; }
  /// The fitted trees.
  const std::vector<DecisionTree>& trees() const noexcept { return trees_; }

 private:
  Params p_;
  std::vector<DecisionTree> trees_;
};

}  // namespace midhmi::signal
