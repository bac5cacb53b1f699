#pragma once
// Adam and AdamW with PyTorch's semantics (torch.optim.Adam / AdamW, 1.13):
//   m = b1 m + (1 - b1) g,  v = b2 v + (1 - b2) g^2
//   p -= lr / (1 - b1^t) * m / (sqrt(v) / sqrt(1 - b2^t) + eps)
// Adam's weight_decay adds wd p to the gradient first (coupled, L2);
// AdamW's multiplies p by (1 - lr wd) first (decoupled). The moments are
// kept in double whatever the parameters' type.
#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace midhmi::train {

struct AdamOptions {
  double lr = 1e-3;
  double beta1 = 0.9, beta2 = 0.999;
  double eps = 1e-8;
  double weight_decay = 0.0;
  bool decoupled = false;  ///< true: AdamW
};

template <class T>
class Adam {
 public:
  explicit Adam(const AdamOptions& o = {}) : o_(o) {}

  /// Registers a parameter tensor: its values and the gradient buffer the
  /// backward pass fills (both outlive the optimiser, same size), and its
  /// learning rate relative to lr() (PyTorch's parameter groups: a part
  /// adapted more slowly than the rest).
  void add(T* value, const T* grad, Eigen::Index size, double lr_scale = 1.0) {
    tensors_.push_back({value, grad, size, lr_scale, Eigen::VectorXd::Zero(size), Eigen::VectorXd::Zero(size)});
  }

  void step() {
    ++t_;
    const double bc1 = 1.0 - std::pow(o_.beta1, double(t_));
    const double bc2_sqrt = std::sqrt(1.0 - std::pow(o_.beta2, double(t_)));
    for (auto& x : tensors_) {
      const double lr = o_.lr * x.lr_scale;
      const double step_size = lr / bc1;
      Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, 1>> p(x.value, x.size);
      const Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, 1>> g_in(x.grad, x.size);
      Eigen::VectorXd g = g_in.template cast<double>();
      Eigen::VectorXd pd = p.template cast<double>();
      if (o_.weight_decay != 0) {
        if (o_.decoupled) pd *= 1.0 - lr * o_.weight_decay;
        else g += o_.weight_decay * pd;
      }
      x.m = o_.beta1 * x.m + (1 - o_.beta1) * g;
      x.v = o_.beta2 * x.v + (1 - o_.beta2) * g.cwiseProduct(g);
      pd.array() -= step_size * x.m.array() / (x.v.array().sqrt() / bc2_sqrt + o_.eps);
      p = pd.template cast<T>();
    }
  }

  void set_lr(double lr) noexcept { o_.lr = lr; }
  double lr() const noexcept { return o_.lr; }
  long steps() const noexcept { return t_; }

 private:
  struct Tensor {
    T* value;
    const T* grad;
    Eigen::Index size;
    double lr_scale;
    Eigen::VectorXd m, v;
  };
  AdamOptions o_;
  std::vector<Tensor> tensors_;
  long t_ = 0;
};

/// torch.nn.utils.clip_grad_norm_: scales every gradient by
/// min(1, max_norm / (total_norm + 1e-6)); returns the total norm before.
template <class T>
double clip_grad_norm(const std::vector<std::pair<T*, Eigen::Index>>& grads, double max_norm) {
  double sq = 0;
  for (const auto& [g, n] : grads) sq += Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, 1>>(g, n).template cast<double>().squaredNorm();
  const double total = std::sqrt(sq);
  const double coef = std::min(1.0, max_norm / (total + 1e-6));
  if (coef < 1.0)
    for (const auto& [g, n] : grads) Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, 1>>(g, n) *= T(coef);
  return total;
}

/// Learning-rate schedules over epochs.
struct Schedule {
  enum Kind { constant, cosine, step } kind = cosine;
  double lr = 1e-3;
  double min_lr = 0.0;      ///< cosine: the final rate
  int total_epochs = 50;    ///< cosine: over this many epochs
  int step_epochs = 20;     ///< step: every this many epochs ...
  double gamma = 0.1;       ///< ... multiply by this

  double at(int epoch) const noexcept {
    switch (kind) {
      case constant: return lr;
      case cosine:
        return min_lr + (lr - min_lr) * 0.5 * (1.0 + std::cos(3.14159265358979323846 * std::min(epoch, total_epochs) / total_epochs));
      case step: return lr * std::pow(gamma, double(epoch / step_epochs));
    }
    return lr;
  }
};

}  // namespace midhmi::train
