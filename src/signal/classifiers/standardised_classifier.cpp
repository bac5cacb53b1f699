#include "midhmi/signal/classifiers/standardised_classifier.hpp"

#include <string>

#include "midhmi/core/error.hpp"

namespace midhmi::signal {

StandardisedClassifier::StandardisedClassifier(std::unique_ptr<Classifier> inner) : inner_(std::move(inner)) {
  if (!inner_) throw ConfigError("StandardisedClassifier: no classifier");
}

void StandardisedClassifier::fit(const Eigen::MatrixXd& X, const std::vector<int>& y, int n_classes) {
  begin_fit(X, y, n_classes, name());
  standardiser_.fit(X);
  inner_->fit(standardiser_.transform_rows(X), y, n_classes);
  end_fit(n_classes, X.cols());
}

void StandardisedClassifier::fit_standardised(const Standardiser& standardiser, const Eigen::MatrixXd& z,
                                              const std::vector<int>& y, int n_classes) {
  if (!standardiser.fitted()) throw ConfigError(std::string(name()) + ": fit_standardised with an unfitted standardiser");
  if (standardiser.mean().size() != z.cols())
    throw ConfigError(std::string(name()) + ": " + std::to_string(z.cols()) + " features; the standardiser has " +
                      std::to_string(standardiser.mean().size()));
  begin_fit(z, y, n_classes, name());
  standardiser_ = standardiser;
  inner_->fit(z, y, n_classes);
  end_fit(n_classes, z.cols());
}

int StandardisedClassifier::predict(const Eigen::VectorXd& x) const {
  check_query(x);
  return inner_->predict(standardiser_.transform(x));
}

Eigen::VectorXd StandardisedClassifier::predict_proba(const Eigen::VectorXd& x) const {
  check_query(x);
  return inner_->predict_proba(standardiser_.transform(x));
}

}  // namespace midhmi::signal
