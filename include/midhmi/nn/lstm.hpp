#pragma once
// One-layer LSTM with PyTorch's parameters and gate order (i, f, g, o):
//   g = W_ih x + b_ih + W_hh h + b_hh
//   i = sigmoid(g_i), f = sigmoid(g_f), c~ = tanh(g_g), o = sigmoid(g_o)
//   c = f c + i c~,  h = o tanh(c)
// One step per call; the state (h, c) persists between calls and can be
// read, set and reset (the decoder resets it at gesture transitions).
#include "midhmi/nn/param.hpp"
#include "midhmi/nn/tensor.hpp"

namespace midhmi::nn {

/// One-layer LSTM with PyTorch's parameters and gate order; one time step per call, the state kept.
template <class T>
class Lstm {
 public:
  Lstm() = default;
  /// Zero weights and state until load().
  Lstm(int input_size, int hidden_size)
      : in_(input_size), h_size_(hidden_size), w_ih_(Mat<T>::Zero(4 * hidden_size, input_size)),
        w_hh_(Mat<T>::Zero(4 * hidden_size, hidden_size)), b_(Vec<T>::Zero(4 * hidden_size)), gates_(4 * hidden_size),
        h_(Vec<T>::Zero(hidden_size)), c_(Vec<T>::Zero(hidden_size)) {}

  int input_size() const noexcept { return in_; }  ///< inputs per step
  int hidden_size() const noexcept { return h_size_; }  ///< units of h and c

  /// Appends the tensors it reads under `prefix` (PyTorch names and shapes); `why` explains the shapes in errors.
  void describe(const std::string& prefix, ParamSpecs& out, const std::string& why = "") const {
    out.push_back({join(prefix, "weight_ih_l0"), {4 * h_size_, in_}, false, false, why});
    out.push_back({join(prefix, "weight_hh_l0"), {4 * h_size_, h_size_}, false, false, why});
    out.push_back({join(prefix, "bias_ih_l0"), {4 * h_size_}, false, false, why});
    out.push_back({join(prefix, "bias_hh_l0"), {4 * h_size_}, false, false, why});
  }

  /// Reads its tensors under `prefix` from `src` (checked against describe() first).
  void load(const std::string& prefix, const ParamSource& src) {
    const auto wih = src.values(join(prefix, "weight_ih_l0"));
    const auto whh = src.values(join(prefix, "weight_hh_l0"));
    const auto bih = src.values(join(prefix, "bias_ih_l0"));
    const auto bhh = src.values(join(prefix, "bias_hh_l0"));
    for (int r = 0; r < 4 * h_size_; ++r) {
      for (int i = 0; i < in_; ++i) w_ih_(r, i) = T(wih[std::size_t(r) * in_ + i]);
      for (int i = 0; i < h_size_; ++i) w_hh_(r, i) = T(whh[std::size_t(r) * h_size_ + i]);
      b_[r] = T(bih[r] + bhh[r]);
    }
  }

  /// One time step; returns the new h.
  const Vec<T>& step(VecIn<T> x) noexcept {
    const int H = h_size_;
    gates_.noalias() = w_ih_ * x;
    gates_.noalias() += w_hh_ * h_;
    gates_ += b_;
    auto a = gates_.array();
    a.segment(0, 2 * H) = T(1) / (T(1) + (-a.segment(0, 2 * H)).exp());  // i, f
    a.segment(2 * H, H) = a.segment(2 * H, H).tanh();                    // g
    a.segment(3 * H, H) = T(1) / (T(1) + (-a.segment(3 * H, H)).exp());  // o
    c_ = a.segment(H, H).matrix().cwiseProduct(c_) + a.segment(0, H).matrix().cwiseProduct(a.segment(2 * H, H).matrix());
    h_ = a.segment(3 * H, H).matrix().cwiseProduct(c_.array().tanh().matrix());
    return h_;
  }

  /// Zeroes h and c (at a gesture transition).
  void reset() noexcept {
    h_.setZero();
    c_.setZero();
  }
  const Vec<T>& h() const noexcept { return h_; }  ///< hidden state
  const Vec<T>& c() const noexcept { return c_; }  ///< cell state
  /// Sets the state, e.g. to resume a sequence (sizes hidden_size()).
  void set_state(VecIn<T> h, VecIn<T> c) noexcept {
    h_ = h;
    c_ = c;
  }

 private:
  int in_ = 0, h_size_ = 0;
  Mat<T> w_ih_, w_hh_;
  Vec<T> b_, gates_, h_, c_;
};

}  // namespace midhmi::nn
