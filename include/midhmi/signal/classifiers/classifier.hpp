#pragma once
// The interface of midhmi's classical classifiers (the offline baselines):
// fit on n feature vectors (the rows of X, n x d) with labels 0..K-1, then
// predict one feature vector at a time.
//
// Shared rules:
// - predict(x) is the argmax of predict_proba(x) (or of the discriminant it
//   comes from), ties going to the lower class index.
// - A class with no training sample is allowed (K is the caller's class
//   count, not the count seen); it gets probability 0 where the model can
//   say so (LDA's prior, the leaves' frequencies, KNN's votes).
// - ConfigError for misuse: X and y of different lengths, K < 1, bad
//   parameters, predict before fit or with the wrong dimension.
//   InputError for bad data: no samples, a label outside 0..K-1, a
//   non-finite value.
#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace midhmi::signal {

/// A classical classifier (the offline baselines): fit on feature vectors with labels 0..K-1, predict one at a time.
class Classifier {
 public:
  virtual ~Classifier() = default;

  /// Fits on the rows of X (n x d) with labels y[i] in 0..n_classes-1.
  virtual void fit(const Eigen::MatrixXd& X, const std::vector<int>& y, int n_classes) = 0;
  /// The class of one feature vector (d values).
  virtual int predict(const Eigen::VectorXd& x) const = 0;
  /// One probability per class, summing to 1.
  virtual Eigen::VectorXd predict_proba(const Eigen::VectorXd& x) const = 0;
  /// LibEMG-style short name: "LDA", "KNN", "DT", "RF".
  virtual std::string_view name() const noexcept = 0;

  /// fit() has succeeded.
  bool fitted() const noexcept { return n_classes_ > 0; }
  /// K, as given to fit().
  int n_classes() const noexcept { return n_classes_; }
  /// D, as seen by fit().
  Eigen::Index n_features() const noexcept { return n_features_; }

  /// predict for every row of X.
  std::vector<int> predict_rows(const Eigen::MatrixXd& X) const;

 protected:
  /// The checks every fit starts with (see the top of this file); the
  /// message starts with `who`. Forgets any earlier fit, so that a fit that
  /// throws leaves the classifier unfitted.
  void begin_fit(const Eigen::MatrixXd& X, const std::vector<int>& y, int n_classes, std::string_view who);
  /// Called by a fit that succeeded.
  void end_fit(int n_classes, Eigen::Index n_features) noexcept {
    n_classes_ = n_classes;
    n_features_ = n_features;
  }
  /// The checks every predict starts with.
  void check_query(const Eigen::VectorXd& x) const;

 private:
  int n_classes_ = 0;
  Eigen::Index n_features_ = 0;
};

/// A class-count histogram of labels already checked to be in 0..n_classes-1.
std::vector<int> class_counts(const std::vector<int>& y, int n_classes);

/// The index of the largest entry, the first one on ties.
inline int argmax_lowest(const Eigen::VectorXd& v) noexcept {
  int best = 0;
  for (Eigen::Index k = 1; k < v.size(); ++k)
    if (v[k] > v[best]) best = int(k);
  return best;
}

}  // namespace midhmi::signal
