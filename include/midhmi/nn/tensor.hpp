#pragma once
// The tensors of the nn module: a window is a C x T column-major Eigen
// matrix (column t holds every channel at time t), as PyTorch's N x C x T
// without the batch. Parameters keep PyTorch's shapes in files and are
// rearranged at load.
#include <Eigen/Core>
#include <cmath>
#include <string>

namespace midhmi::nn {

/// A C x T window, column-major: column t holds every channel at time t.
template <class T>
using Mat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <class T>
using Vec = Eigen::Matrix<T, Eigen::Dynamic, 1>;  ///< column vector
template <class T>
using RowVec = Eigen::Matrix<T, 1, Eigen::Dynamic>;  ///< row vector
/// Views that accept a matrix or a leftCols(T) block of a prepared buffer
/// without copying.
template <class T>
using In = Eigen::Ref<const Mat<T>>;
template <class T>
using Out = Eigen::Ref<Mat<T>>;  ///< writable view, as In
template <class T>
using VecIn = Eigen::Ref<const Vec<T>>;  ///< read-only view of a vector or a segment
template <class T>
using VecOut = Eigen::Ref<Vec<T>>;  ///< writable view of a vector or a segment

/// max(x, 0) in place; takes writable expressions (blocks), like sigmoid_inplace().
template <class Derived>
void relu_inplace(const Eigen::MatrixBase<Derived>& x_) noexcept {
  auto& x = const_cast<Eigen::MatrixBase<Derived>&>(x_);
  x = x.cwiseMax(typename Derived::Scalar(0));
}

/// Takes writable expressions too (x.array(), blocks): Eigen's documented
/// const_cast idiom for functions that write through an expression.
template <class Derived>
void sigmoid_inplace(const Eigen::ArrayBase<Derived>& x_) noexcept {
  using T = typename Derived::Scalar;
  auto& x = const_cast<Eigen::ArrayBase<Derived>&>(x_);
  x = T(1) / (T(1) + (-x).exp());
}

/// "a.b" from a prefix and a name; the name alone for an empty prefix.
inline std::string join(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "." + name;
}

}  // namespace midhmi::nn
