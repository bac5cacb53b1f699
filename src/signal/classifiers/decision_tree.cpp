#include "midhmi/signal/classifiers/decision_tree.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <utility>

#include "midhmi/core/error.hpp"
#include "midhmi/core/random.hpp"

namespace midhmi::signal {
namespace {

struct Split {
  int feature = -1;
  double threshold = 0.0;
};

/// The best split of one node's rows, or feature -1 when there is none.
class SplitSearch {
 public:
  SplitSearch(const Eigen::MatrixXd& X, const std::vector<int>& y, int n_classes, int min_leaf)
      : X_(X), y_(y), n_classes_(n_classes), min_leaf_(min_leaf) {}

  Split best(const std::vector<int>& rows, const std::vector<int>& feature_order, int max_features) {
    Split best;
    // n * (weighted Gini) of the best split so far; lower is better.
    double best_score = std::numeric_limits<double>::infinity();
    // Rounding differences between mathematically equal scores must not
    // decide a tie: the first split examined keeps it.
    const double tie = 1e-12 * double(rows.size());
    int examined = 0;
    for (const int j : feature_order) {
      if (examined >= max_features && best.feature >= 0) break;
      ++examined;
      sorted_.resize(rows.size());
      for (std::size_t r = 0; r < rows.size(); ++r) sorted_[r] = {X_(rows[r], j), y_[std::size_t(rows[r])]};
      // Whole pairs compare, so equal values sort the same way every time.
      std::sort(sorted_.begin(), sorted_.end());
      left_.assign(std::size_t(n_classes_), 0);
      right_.assign(std::size_t(n_classes_), 0);
      for (const auto& s : sorted_) ++right_[std::size_t(s.second)];
      // Sums of squared class counts, kept exactly in integers.
      std::int64_t sq_left = 0, sq_right = 0;
      for (const int c : right_) sq_right += std::int64_t(c) * c;
      const auto m = std::int64_t(sorted_.size());
      for (std::int64_t i = 0; i + 1 < m; ++i) {
        const int label = sorted_[std::size_t(i)].second;
        sq_left += 2 * std::int64_t(left_[std::size_t(label)]) + 1;
        sq_right -= 2 * std::int64_t(right_[std::size_t(label)]) - 1;
        ++left_[std::size_t(label)];
        --right_[std::size_t(label)];
        const double a = sorted_[std::size_t(i)].first, b = sorted_[std::size_t(i + 1)].first;
        const std::int64_t n_left = i + 1, n_right = m - n_left;
        if (!(a < b) || n_left < min_leaf_ || n_right < min_leaf_) continue;
        const double score = (double(n_left) - double(sq_left) / double(n_left)) +
                             (double(n_right) - double(sq_right) / double(n_right));
        if (score < best_score - tie) {
          best_score = score;
          best.feature = j;
          double t = a / 2 + b / 2;  // halves first: no overflow near the largest doubles
          if (!(t < b)) t = a;       // adjacent doubles: b must still go right
          best.threshold = t;
        }
      }
    }
    return best;
  }

 private:
  const Eigen::MatrixXd& X_;
  const std::vector<int>& y_;
  int n_classes_, min_leaf_;
  std::vector<std::pair<double, int>> sorted_;
  std::vector<int> left_, right_;
};

}  // namespace

DecisionTree::DecisionTree(const Params& p) : p_(p) {
  if (p_.max_depth && *p_.max_depth < 0)
    throw ConfigError("DT: max_depth must be >= 0, got " + std::to_string(*p_.max_depth));
  if (p_.min_samples_leaf < 1)
    throw ConfigError("DT: min_samples_leaf must be >= 1, got " + std::to_string(p_.min_samples_leaf));
  if (p_.max_features && *p_.max_features < 1)
    throw ConfigError("DT: max_features must be >= 1, got " + std::to_string(*p_.max_features));
}

void DecisionTree::fit(const Eigen::MatrixXd& X, const std::vector<int>& y, int n_classes) {
  std::vector<int> rows(std::size_t(X.rows()));
  std::iota(rows.begin(), rows.end(), 0);
  fit_rows(X, y, n_classes, rows);
}

void DecisionTree::fit_rows(const Eigen::MatrixXd& X, const std::vector<int>& y, int n_classes,
                            const std::vector<int>& rows) {
  begin_fit(X, y, n_classes, "DT");
  if (rows.empty()) throw ConfigError("DT: no rows to fit on");
  for (const int r : rows)
    if (r < 0 || r >= X.rows())
      throw ConfigError("DT: row " + std::to_string(r) + " is outside X's " + std::to_string(X.rows()) + " rows");

  const int d = int(X.cols());
  const int max_features = p_.max_features ? std::min(*p_.max_features, d) : d;
  Rng rng(p_.seed);
  std::vector<int> feature_order(static_cast<std::size_t>(d));
  std::iota(feature_order.begin(), feature_order.end(), 0);
  SplitSearch search(X, y, n_classes, p_.min_samples_leaf);

  std::vector<Node> nodes;
  auto add_node = [&](const std::vector<int>& node_rows, int depth) {
    Node node;
    node.depth = depth;
    node.n_samples = int(node_rows.size());
    node.proba = Eigen::VectorXd::Zero(n_classes);
    for (const int r : node_rows) node.proba[y[std::size_t(r)]] += 1.0;
    node.proba /= double(node_rows.size());
    nodes.push_back(std::move(node));
    return int(nodes.size()) - 1;
  };

  struct Pending {
    int node;
    std::vector<int> rows;
  };
  // An explicit stack: an unbounded tree on n samples can be n deep.
  std::vector<Pending> stack;
  stack.push_back({add_node(rows, 0), rows});
  while (!stack.empty()) {
    Pending task = std::move(stack.back());
    stack.pop_back();
    const int depth = nodes[std::size_t(task.node)].depth;
    const bool pure = nodes[std::size_t(task.node)].proba.maxCoeff() == 1.0;
    if (pure || (p_.max_depth && depth >= *p_.max_depth) ||
        task.rows.size() < 2 * std::size_t(p_.min_samples_leaf))
      continue;
    if (max_features < d) shuffle(feature_order, rng);
    const Split split = search.best(task.rows, feature_order, max_features);
    if (split.feature < 0) continue;

    std::vector<int> left, right;
    for (const int r : task.rows) (X(r, split.feature) <= split.threshold ? left : right).push_back(r);
    const int l = add_node(left, depth + 1);
    const int r = add_node(right, depth + 1);
    Node& parent = nodes[std::size_t(task.node)];
    parent.feature = split.feature;
    parent.threshold = split.threshold;
    parent.left = l;
    parent.right = r;
    // Right first, so that the left subtree is grown first.
    stack.push_back({r, std::move(right)});
    stack.push_back({l, std::move(left)});
  }
  nodes_ = std::move(nodes);
  end_fit(n_classes, X.cols());
}

const DecisionTree::Node& DecisionTree::leaf(const Eigen::VectorXd& x) const {
  check_query(x);
  const Node* node = &nodes_.front();
  while (!node->is_leaf()) node = &nodes_[std::size_t(x[node->feature] <= node->threshold ? node->left : node->right)];
  return *node;
}

int DecisionTree::predict(const Eigen::VectorXd& x) const { return argmax_lowest(leaf(x).proba); }

Eigen::VectorXd DecisionTree::predict_proba(const Eigen::VectorXd& x) const { return leaf(x).proba; }

int DecisionTree::depth() const noexcept {
  int out = 0;
  for (const Node& n : nodes_) out = std::max(out, n.depth);
  return out;
}

int DecisionTree::n_leaves() const noexcept {
  return int(std::count_if(nodes_.begin(), nodes_.end(), [](const Node& n) { return n.is_leaf(); }));
}

}  // namespace midhmi::signal
