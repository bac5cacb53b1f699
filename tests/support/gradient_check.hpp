#pragma once
// Central finite differences for the training-form layers, in double.
//
// The loss of a check is sum(R * outputs) with fixed random weights R, so
// its gradient with respect to the outputs is R: backward(R) must give the
// gradient that the differences measure. A ReLU kink that falls within the
// step of an element makes its difference meaningless; such an element is
// found by comparing the steps h and h/2 (a smooth function gives the same
// value to ~1e-10) and left out, and a check fails if more than a few are.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "midhmi/core/thread_pool.hpp"
#include "midhmi/nn/train/batch.hpp"
#include "midhmi/nn/train/parameters.hpp"

namespace midhmi::nn::train::test {

using Matd = Mat<double>;
using Vecd = Vec<double>;

/// Uniform random values on [lo, hi) in the windows of a batch matrix, zero padding.
inline Matd random_batch(Index rows, const BatchLayout& l, std::mt19937& rng, double lo = -1.0, double hi = 1.0) {
  std::uniform_real_distribution<double> u(lo, hi);
  Matd m = Matd::Zero(rows, l.cols());
  for (int w = 0; w < l.n; ++w)
    for (Index c = l.first(w); c < l.first(w) + l.t; ++c)
      for (Index r = 0; r < rows; ++r) m(r, c) = u(rng);
  return m;
}

inline Matd random_matrix(Index rows, Index cols, std::mt19937& rng, double lo = -1.0, double hi = 1.0) {
  std::uniform_real_distribution<double> u(lo, hi);
  Matd m(rows, cols);
  for (Index i = 0; i < m.size(); ++i) m.data()[i] = u(rng);
  return m;
}

/// sum(R * y), the loss of a check.
inline double weighted_sum(const Eigen::Ref<const Matd>& y, const Matd& r) { return (y.array() * r.array()).sum(); }

struct GradientReport {
  double relative_error = 0;  ///< |fd - analytic| / max(|fd|, |analytic|, 1e-3) over the checked elements
  int checked = 0;
  int skipped = 0;  ///< elements at a kink
};

/// Checks `analytic` (the gradient of loss() with respect to the values at
/// `x`) against central differences, on at most `max_checks` of the
/// `candidates` (indices into x). loss() must recompute everything from x.
inline GradientReport finite_differences(double* x, const std::vector<Index>& candidates, const Vecd& analytic,
                                         const std::function<double()>& loss, int max_checks = 24, double h = 1e-5) {
  std::vector<Index> idx;
  if (Index(candidates.size()) <= max_checks) {
    idx = candidates;
  } else {
    std::mt19937 pick(unsigned(candidates.size()));
    std::uniform_int_distribution<std::size_t> u(0, candidates.size() - 1);
    for (int k = 0; k < max_checks; ++k) idx.push_back(candidates[u(pick)]);
  }
  auto diff = [&](Index i, double step) {
    const double x0 = x[i];
    x[i] = x0 + step;
    const double up = loss();
    x[i] = x0 - step;
    const double down = loss();
    x[i] = x0;
    return (up - down) / (2 * step);
  };
  // Gradients below kFloor count as zero: a tensor whose true gradient is 0
  // (a bias before a training-mode BatchNorm) is checked in absolute terms.
  constexpr double kFloor = 1e-3;
  const double scale = std::max(kFloor, analytic.cwiseAbs().maxCoeff());
  GradientReport rep;
  double err2 = 0, ref2 = 0;
  for (Index i : idx) {
    const double fd = diff(i, h), fd_half = diff(i, h / 2);
    if (std::abs(fd - fd_half) > 1e-5 * scale) {
      ++rep.skipped;
      continue;
    }
    ++rep.checked;
    err2 += (fd - analytic[i]) * (fd - analytic[i]);
    ref2 += std::max(fd * fd, analytic[i] * analytic[i]);
  }
  rep.relative_error = std::sqrt(err2 / std::max(ref2, rep.checked * kFloor * kFloor));
  return rep;
}

inline ::testing::AssertionResult judge(const std::string& what, const GradientReport& r, double tol) {
  const int allowed_skips = std::max(1, r.checked / 10);
  if (std::getenv("MIDHMI_GRADIENT_REPORT"))  // every check's numbers, for a look at the margins
    std::printf("  %-40s rel %.2e  checked %d  kinks %d\n", what.c_str(), r.relative_error, r.checked, r.skipped);
  if (r.checked > 0 && r.relative_error < tol && r.skipped <= allowed_skips) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << what << ": relative error " << r.relative_error << " over " << r.checked
                                       << " elements (" << r.skipped << " at kinks), tolerance " << tol;
}

/// The check of a whole tensor of n values, as a gtest assertion.
inline ::testing::AssertionResult gradient_matches(const std::string& what, double* x, Index n, const Vecd& analytic,
                                                   const std::function<double()>& loss, double tol = 1e-6,
                                                   int max_checks = 24) {
  std::vector<Index> all(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) all[std::size_t(i)] = i;
  return judge(what, finite_differences(x, all, analytic, loss, max_checks), tol);
}

/// The check of a batch matrix's windows (its padding is zero by contract,
/// not a variable).
inline ::testing::AssertionResult batch_gradient_matches(const std::string& what, Matd& x, const BatchLayout& l,
                                                         const Eigen::Ref<const Matd>& dx,
                                                         const std::function<double()>& loss, double tol = 1e-6,
                                                         int max_checks = 60) {
  std::vector<Index> inside;
  for (int w = 0; w < l.n; ++w)
    for (Index c = l.first(w); c < l.first(w) + l.t; ++c)
      for (Index r = 0; r < x.rows(); ++r) inside.push_back(c * x.rows() + r);
  const Matd d = dx;
  return judge(what, finite_differences(x.data(), inside, Eigen::Map<const Vecd>(d.data(), d.size()), loss, max_checks),
               tol);
}

/// Checks every trainable tensor of a state dict; grads must hold the
/// analytic gradient of loss() (zero_grad, forward, backward(R) before).
inline void check_parameters(const StateDict<double>& state, const std::function<double()>& loss, double tol = 1e-6,
                             int max_checks = 24) {
  // The analytic gradients first: the differences re-run forward, which
  // leaves the gradients alone but the check must not depend on it.
  std::vector<Vecd> grads;
  for (auto* p : state.parameters()) grads.push_back(p->grad);
  std::size_t k = 0;
  for (const auto& e : state.entries()) {
    if (e.kind != StateDict<double>::Kind::parameter) continue;
    EXPECT_TRUE(
        gradient_matches(e.name, e.tensor->value.data(), e.tensor->value.size(), grads[k], loss, tol, max_checks));
    ++k;
  }
}

/// A layer's tensors (parameters and buffers), unprefixed.
template <class Layer>
StateDict<double> state_of(Layer& layer) {
  StateDict<double> s;
  layer.state("", s);
  return s;
}

/// The whole check of a layer on a batch: for the loss sum(R * forward(x)),
/// backward(R) gives the gradient of the input (named `input`) and of every
/// parameter.
template <class Layer>
void check_batch_layer(Layer& layer, const std::string& input, Matd& x, const BatchLayout& l, const Matd& r) {
  auto loss = [&] { return weighted_sum(layer.forward(x, l, serial_pool()), r); };
  const auto s = state_of(layer);
  s.zero_grad();
  layer.forward(x, l, serial_pool());
  const Matd dx = layer.backward(r, serial_pool());
  EXPECT_TRUE(batch_gradient_matches(input, x, l, dx, loss));
  check_parameters(s, loss);
}

/// The analytic gradient of a matrix input, flattened as its storage.
inline Vecd flat(const Eigen::Ref<const Matd>& m) {
  const Matd c = m;
  return Eigen::Map<const Vecd>(c.data(), c.size());
}

}  // namespace midhmi::nn::train::test
