#pragma once
// Offline metrics of decoders, with LibEMG's definitions (its names in
// brackets).
//
// Classification, labels 0..K-1:
//   classification_accuracy [CA]   #(y_pred = y_true) / n
//   confusion_matrix [CONF_MAT]    K x K counts, rows = true class,
//                                  columns = predicted class
//   recall [RECALL]                per class: C(k,k) / sum_j C(k,j)
//   precision [PREC]               per class: C(k,k) / sum_i C(i,k)
//   f1 [F1]                        per class: 2 P R / (P + R)
//   macro_f1                       the mean of f1 over the classes present
// A ratio whose denominator is 0 (a class never true, never predicted, or
// P + R = 0) is 0, as scikit-learn's zero_division=0. macro_f1 averages
// over the classes that occur (a non-zero row or column of the confusion
// matrix), so that declaring more classes than the data holds does not
// lower it.
//
// Regression, n samples (per output: the columns of n x k matrices):
//   r2 [R2]     1 - SS_res / SS_tot, SS_res = sum (y - y_hat)^2,
//               SS_tot = sum (y - mean(y))^2. When y is constant
//               (SS_tot = 0) R2 is undefined; midhmi returns 1 for a
//               perfect prediction (SS_res = 0) and 0 otherwise, as
//               scikit-learn's r2_score does, so that it stays finite.
//   rmse [RMSE] sqrt(SS_res / n)
//   mae [MAE]   sum |y - y_hat| / n
//
// ConfigError for inputs of different sizes or K < 1; InputError for no
// samples, a label outside 0..K-1 or a non-finite value.
#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "midhmi/core/error.hpp"

namespace midhmi::signal {
namespace detail {

inline void check_same_size(std::size_t a, std::size_t b, const char* metric) {
  if (a != b)
    throw ConfigError(std::string(metric) + ": " + std::to_string(a) + " true values but " + std::to_string(b) +
                      " predictions");
  if (a == 0) throw InputError(std::string(metric) + ": no samples");
}

inline void check_finite(const Eigen::VectorXd& v, const char* metric, const char* which) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw InputError(std::string(metric) + ": non-finite " + which + " value at sample " + std::to_string(i));
}

inline void check_confusion(const Eigen::MatrixXi& c, const char* metric) {
  if (c.rows() != c.cols() || c.rows() == 0)
    throw ConfigError(std::string(metric) + ": the confusion matrix must be square and non-empty, got " +
                      std::to_string(c.rows()) + " x " + std::to_string(c.cols()));
  if (c.minCoeff() < 0) throw InputError(std::string(metric) + ": negative count in the confusion matrix");
}

inline double ratio_or_zero(double num, double den) noexcept { return den > 0.0 ? num / den : 0.0; }

// Per class k: confusion(k, k) / totals[k], 0 where the total is 0; with the
// row sums the recall, with the column sums the precision.
inline Eigen::VectorXd diagonal_share(const Eigen::MatrixXi& confusion, const Eigen::VectorXi& totals) {
  Eigen::VectorXd out(confusion.rows());
  for (Eigen::Index k = 0; k < out.size(); ++k) out[k] = ratio_or_zero(confusion(k, k), totals[k]);
  return out;
}

}  // namespace detail

/// CA: the fraction of predictions equal to the true label.
inline double classification_accuracy(const std::vector<int>& y_true, const std::vector<int>& y_pred) {
  detail::check_same_size(y_true.size(), y_pred.size(), "CA");
  std::size_t hits = 0;
  for (std::size_t i = 0; i < y_true.size(); ++i) hits += y_true[i] == y_pred[i];
  return double(hits) / double(y_true.size());
}

/// K x K counts; entry (i, j) counts samples of true class i predicted as j.
inline Eigen::MatrixXi confusion_matrix(const std::vector<int>& y_true, const std::vector<int>& y_pred,
                                        int n_classes) {
  if (n_classes < 1) throw ConfigError("CONF_MAT: n_classes must be >= 1, got " + std::to_string(n_classes));
  detail::check_same_size(y_true.size(), y_pred.size(), "CONF_MAT");
  Eigen::MatrixXi c = Eigen::MatrixXi::Zero(n_classes, n_classes);
  for (std::size_t i = 0; i < y_true.size(); ++i) {
    for (const int label : {y_true[i], y_pred[i]})
      if (label < 0 || label >= n_classes)
        throw InputError("CONF_MAT: label " + std::to_string(label) + " at sample " + std::to_string(i) +
                         " is outside 0.." + std::to_string(n_classes - 1));
    ++c(y_true[i], y_pred[i]);
  }
  return c;
}

/// Per class: correct / true samples of the class (0 for an absent class).
inline Eigen::VectorXd recall(const Eigen::MatrixXi& confusion) {
  detail::check_confusion(confusion, "RECALL");
  return detail::diagonal_share(confusion, confusion.rowwise().sum());
}

/// Per class: correct / predictions of the class (0 if never predicted).
inline Eigen::VectorXd precision(const Eigen::MatrixXi& confusion) {
  detail::check_confusion(confusion, "PREC");
  return detail::diagonal_share(confusion, confusion.colwise().sum().transpose());
}

/// Per class: the harmonic mean of precision and recall (0 when both are 0).
inline Eigen::VectorXd f1(const Eigen::MatrixXi& confusion) {
  const Eigen::VectorXd p = precision(confusion), r = recall(confusion);
  Eigen::VectorXd f(p.size());
  for (Eigen::Index k = 0; k < f.size(); ++k) f[k] = detail::ratio_or_zero(2.0 * p[k] * r[k], p[k] + r[k]);
  return f;
}

/// The mean per-class F1 over the classes that occur as true or predicted.
inline double macro_f1(const Eigen::MatrixXi& confusion) {
  const Eigen::VectorXd f = f1(confusion);
  double sum = 0.0;
  int present = 0;
  for (Eigen::Index k = 0; k < f.size(); ++k)
    if (confusion.row(k).sum() > 0 || confusion.col(k).sum() > 0) {
      sum += f[k];
      ++present;
    }
  return detail::ratio_or_zero(sum, present);
}

/// Coefficient of determination (see the top of this file for constant y).
inline double r2(const Eigen::VectorXd& y_true, const Eigen::VectorXd& y_pred) {
  detail::check_same_size(std::size_t(y_true.size()), std::size_t(y_pred.size()), "R2");
  detail::check_finite(y_true, "R2", "true");
  detail::check_finite(y_pred, "R2", "predicted");
  const double ss_res = (y_true - y_pred).squaredNorm();
  // Tested exactly: the mean of equal values can round off them.
  if ((y_true.array() == y_true[0]).all()) return ss_res == 0.0 ? 1.0 : 0.0;
  const double ss_tot = (y_true.array() - y_true.mean()).square().sum();
  return 1.0 - ss_res / ss_tot;
}

/// Root mean squared error.
inline double rmse(const Eigen::VectorXd& y_true, const Eigen::VectorXd& y_pred) {
  detail::check_same_size(std::size_t(y_true.size()), std::size_t(y_pred.size()), "RMSE");
  detail::check_finite(y_true, "RMSE", "true");
  detail::check_finite(y_pred, "RMSE", "predicted");
  return std::sqrt((y_true - y_pred).squaredNorm() / double(y_true.size()));
}

/// Mean absolute error.
inline double mae(const Eigen::VectorXd& y_true, const Eigen::VectorXd& y_pred) {
  detail::check_same_size(std::size_t(y_true.size()), std::size_t(y_pred.size()), "MAE");
  detail::check_finite(y_true, "MAE", "true");
  detail::check_finite(y_pred, "MAE", "predicted");
  return (y_true - y_pred).cwiseAbs().sum() / double(y_true.size());
}

namespace detail {

template <class Metric>
Eigen::VectorXd per_output(const Eigen::MatrixXd& y_true, const Eigen::MatrixXd& y_pred, const char* metric,
                           Metric m) {
  if (y_true.rows() != y_pred.rows() || y_true.cols() != y_pred.cols())
    throw ConfigError(std::string(metric) + ": true values " + std::to_string(y_true.rows()) + " x " +
                      std::to_string(y_true.cols()) + " but predictions " + std::to_string(y_pred.rows()) + " x " +
                      std::to_string(y_pred.cols()));
  Eigen::VectorXd out(y_true.cols());
  for (Eigen::Index j = 0; j < out.size(); ++j) out[j] = m(y_true.col(j), y_pred.col(j));
  return out;
}

}  // namespace detail

/// r2 of each column of n x k matrices (one value per output).
inline Eigen::VectorXd r2_per_output(const Eigen::MatrixXd& y_true, const Eigen::MatrixXd& y_pred) {
  return detail::per_output(y_true, y_pred, "R2", [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return r2(a, b); });
}
/// rmse of each column of n x k matrices.
inline Eigen::VectorXd rmse_per_output(const Eigen::MatrixXd& y_true, const Eigen::MatrixXd& y_pred) {
  return detail::per_output(y_true, y_pred, "RMSE",
                            [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return rmse(a, b); });
}
/// mae of each column of n x k matrices.
inline Eigen::VectorXd mae_per_output(const Eigen::MatrixXd& y_true, const Eigen::MatrixXd& y_pred) {
  return detail::per_output(y_true, y_pred, "MAE",
                            [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return mae(a, b); });
}

}  // namespace midhmi::signal
