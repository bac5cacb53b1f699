#include "midhmi/signal/classifiers/random_forest.hpp"

#include <cmath>
#include <numeric>

#include "midhmi/core/error.hpp"
#include "midhmi/core/random.hpp"

namespace midhmi::signal {
namespace {

DecisionTree::Params tree_params(const RandomForest::Params& p, std::optional<int> max_features, std::uint64_t seed) {
  DecisionTree::Params t;
  t.max_depth = p.max_depth;
  t.min_samples_leaf = p.min_samples_leaf;
  t.max_features = max_features;
  t.seed = seed;
  return t;
}

}  // namespace

RandomForest::RandomForest(const Params& p) : p_(p) {
  if (p_.n_trees < 1) throw ConfigError("RF: n_trees must be >= 1, got " + std::to_string(p_.n_trees));
  DecisionTree check(tree_params(p_, p_.max_features, 0));  // the trees' own parameter checks
}

void RandomForest::fit(const Eigen::MatrixXd& X, const std::vector<int>& y, int n_classes) {
  begin_fit(X, y, n_classes, "RF");
  const Eigen::Index n = X.rows();
  const int max_features =
      p_.max_features ? *p_.max_features : std::max(1, int(std::floor(std::sqrt(double(X.cols())))));

  std::vector<DecisionTree> trees;
  trees.reserve(std::size_t(p_.n_trees));
  std::vector<int> rows(static_cast<std::size_t>(n));
  for (int t = 0; t < p_.n_trees; ++t) {
    Rng rng(mix_seed(p_.seed ^ mix_seed(std::uint64_t(t))));
    if (p_.bootstrap)
      for (auto& r : rows) r = int(rng.below(std::uint64_t(n)));
    else
      std::iota(rows.begin(), rows.end(), 0);
    DecisionTree tree(tree_params(p_, max_features, rng.next()));
    tree.fit_rows(X, y, n_classes, rows);
    trees.push_back(std::move(tree));
  }
  trees_ = std::move(trees);
  end_fit(n_classes, X.cols());
}

Eigen::VectorXd RandomForest::predict_proba(const Eigen::VectorXd& x) const {
  check_query(x);
  Eigen::VectorXd p = Eigen::VectorXd::Zero(n_classes());
  for (const DecisionTree& tree : trees_) p += tree.predict_proba(x);
  return p / double(trees_.size());
}

int RandomForest::predict(const Eigen::VectorXd& x) const { return argmax_lowest(predict_proba(x)); }

}  // namespace midhmi::signal
