// Ridge regression: an exact linear target recovered, the closed form of one
// standardised feature, shrinkage towards the mean, and bad input refused.
#include <gtest/gtest.h>

#include <random>

#include "midhmi/core/error.hpp"
#include "midhmi/signal/classifiers/ridge_regression.hpp"

namespace midhmi::signal {
namespace {

TEST(RidgeRegression, RecoversAnExactLinearTarget) {
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd X(200, 3);
  for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = 3.0 * n(rng) + 10.0;
  const Eigen::VectorXd y = (2.0 * X.col(0) - 3.0 * X.col(1)).array() + 5.0;
  RidgeRegression r(1e-10);
  r.fit(X, y);
  const Eigen::VectorXd p = r.predict_rows(X);
  EXPECT_LT((p - y).cwiseAbs().maxCoeff(), 1e-6);
  Eigen::VectorXd x0(3);
  x0 << 1.0, 2.0, 100.0;
  EXPECT_NEAR(r.predict(x0), 2.0 - 6.0 + 5.0, 1e-6);  // the third feature has no weight
}

TEST(RidgeRegression, OneFeatureIsTheClosedFormAndAlphaShrinksIt) {
  // z = (x - mean) / sd over {0, 1, 2, 3}: sum z^2 = n = 4; y = x: sum z y = 4 sd.
  Eigen::MatrixXd X(4, 1);
  X << 0, 1, 2, 3;
  const Eigen::VectorXd y = X.col(0);
  const double sd = std::sqrt(1.25);
  for (const double alpha : {0.0, 1.0, 4.0}) {
    RidgeRegression r(alpha);
    r.fit(X, y);
    EXPECT_NEAR(r.coefficients()[0], 4.0 * sd / (4.0 + alpha), 1e-12) << alpha;
    EXPECT_NEAR(r.intercept(), 1.5, 1e-12);
  }
}

TEST(RidgeRegression, RefusesWhatItCannotFit) {
  EXPECT_THROW(RidgeRegression(-1.0), ConfigError);
  RidgeRegression r;
  EXPECT_THROW(r.predict(Eigen::VectorXd::Zero(2)), ConfigError);
  EXPECT_THROW(r.fit(Eigen::MatrixXd::Zero(3, 2), Eigen::VectorXd::Zero(2)), ConfigError);
  EXPECT_THROW(r.fit(Eigen::MatrixXd::Zero(0, 2), Eigen::VectorXd::Zero(0)), InputError);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(3);
  y[1] = std::nan("");
  EXPECT_THROW(r.fit(Eigen::MatrixXd::Ones(3, 2), y), InputError);
}

}  // namespace
}  // namespace midhmi::signal
