#pragma once
// One-layer LSTM in training form (PyTorch's parameters, gate order i, f, g, o)
// over S sequences of L steps, with backpropagation through time:
//   G_l = W_ih x_l + b_ih + W_hh h_{l-1} + b_hh
//   i, f, o = sigmoid(G_i, G_f, G_o),  g = tanh(G_g)
//   c_l = f c_{l-1} + i g,  h_l = o tanh(c_l)
// backward, l = L-1 .. 0, with dh_L, dc_L the final state's gradient:
//   dh = dH_l + W_hh^T dG_{l+1}
//   dc = dc_{l+1} f_{l+1} + dh o (1 - tanh^2 c_l)
//   dG_l = [dc g i(1-i); dc c_{l-1} f(1-f); dc i (1-g^2); dh tanh(c_l) o(1-o)]
// then dW_ih = dG X^T, dW_hh = dG H_prev^T, db = sum dG (both biases), dX = W_ih^T dG
// as single products over all steps; only W_hh's recursion is step by step.
//
// Truncated BPTT is the caller's: a call covers L steps; the state it
// starts from may be given (the previous call's final state, detached) and
// its gradient is returned (dh0, dc0).
//
// Columns: x, the per-step outputs and their gradients are sequence-major,
// column s L + l = step l of sequence s (PyTorch's reshape of [S, L, ...]);
// the states h0, c0, h_n, c_n are H x S.
#include "midhmi/nn/train/batch.hpp"
#include "midhmi/nn/train/init.hpp"
#include "midhmi/core/thread_pool.hpp"

namespace midhmi::nn::train {

template <class T>
class Lstm {
 public:
  using RowMajor = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using StepMap = Eigen::Map<Mat<T>, 0, Eigen::OuterStride<>>;
  using ConstStepMap = Eigen::Map<const Mat<T>, 0, Eigen::OuterStride<>>;

  Lstm(int input_size, int hidden_size)
      : in_(input_size), h_(hidden_size), w_ih_("weight_ih_l0", {4 * hidden_size, input_size}, true),
        w_hh_("weight_hh_l0", {4 * hidden_size, hidden_size}, true), b_ih_("bias_ih_l0", {4 * hidden_size}, true),
        b_hh_("bias_hh_l0", {4 * hidden_size}, true) {
    if (input_size < 1 || hidden_size < 1) throw ConfigError("LSTM needs positive sizes");
  }

  int input_size() const noexcept { return in_; }
  int hidden_size() const noexcept { return h_; }

  void init(Rng& rng) {
    const double b = default_bound(h_);
    for (Param<T>* p : {&w_ih_, &w_hh_, &b_ih_, &b_hh_}) fill_uniform(*p, b, rng);
  }
  void state(const std::string& prefix, StateDict<T>& out) {
    for (Param<T>* p : {&w_ih_, &w_hh_, &b_ih_, &b_hh_}) out.add(prefix, *p);
  }
  Param<T>& weight_ih() noexcept { return w_ih_; }
  Param<T>& weight_hh() noexcept { return w_hh_; }
  Param<T>& bias_ih() noexcept { return b_ih_; }
  Param<T>& bias_hh() noexcept { return b_hh_; }

  /// x: input x S L (sequence-major); h0, c0: H x S, or 0 x 0 for a zero
  /// state. Returns h of every step, H x S L (sequence-major). x is kept
  /// for backward().
  In<T> forward(In<T> x, int sequences, In<T> h0, In<T> c0, ThreadPool& pool) {
    const int S = sequences;
    if (S < 1 || x.rows() != in_ || x.cols() % S != 0)
      throw ConfigError("LSTM: expected " + std::to_string(in_) + " x (sequences * steps) input");
    const int L = int(x.cols() / S), H = h_, G = 4 * H;
    s_ = S;
    l_ = L;
    x_.set(x);
    // Gate inputs of every step in one product, sequence-major like x.
    auto xg = xg_.resize(G, x.cols());
    pool.parallel_for(0, x.cols(), 256, [&](int, IndexRange r) {
      auto part = xg.middleCols(r.begin, r.size());
      part.colwise() = b_ih_.value + b_hh_.value;
      part.noalias() += Wih() * x.middleCols(r.begin, r.size());
    });
    // Step-major state: block l of S columns is step l; hs/cs block 0 is the initial state.
    auto gates = gates_.resize(G, Index(S) * L);
    auto hs = hs_.resize(H, Index(S) * (L + 1));
    auto cs = cs_.resize(H, Index(S) * (L + 1));
    auto tc = tanh_c_.resize(H, Index(S) * L);
    auto out = out_.resize(H, Index(S) * L);
    set_initial(hs.leftCols(S), h0, "h0");
    set_initial(cs.leftCols(S), c0, "c0");
    const auto whh = Whh();
    for (int l = 0; l < L; ++l) {
      auto g = gates.middleCols(Index(l) * S, S);
      g = ConstStepMap(xg.data() + Index(l) * G, G, S, Eigen::OuterStride<>(Index(G) * L));
      g.noalias() += whh * hs.middleCols(Index(l) * S, S);
      auto ga = g.array();
      ga.topRows(2 * H) = T(1) / (T(1) + (-ga.topRows(2 * H)).exp());  // i, f
      ga.middleRows(2 * H, H) = ga.middleRows(2 * H, H).tanh();        // g
      ga.bottomRows(H) = T(1) / (T(1) + (-ga.bottomRows(H)).exp());    // o
      auto c = cs.middleCols(Index(l + 1) * S, S);
      c = (ga.middleRows(H, H) * cs.middleCols(Index(l) * S, S).array() + ga.topRows(H) * ga.middleRows(2 * H, H))
              .matrix();
      auto t = tc.middleCols(Index(l) * S, S);
      t = c.array().tanh().matrix();
      auto h = hs.middleCols(Index(l + 1) * S, S);
      h = (ga.bottomRows(H) * t.array()).matrix();
      StepMap(out.data() + Index(l) * H, H, S, Eigen::OuterStride<>(Index(H) * L)) = h;
    }
    return out_.view();
  }
  In<T> forward(In<T> x, int sequences, ThreadPool& pool) { return forward(x, sequences, Mat<T>(), Mat<T>(), pool); }

  /// The final state of the last forward, H x S.
  In<T> h_n() const { return hs_.view().rightCols(s_); }
  In<T> c_n() const { return cs_.view().rightCols(s_); }

  /// dh: d loss / d h of every step, H x S L (sequence-major); dh_n, dc_n:
  /// the final state's gradient (H x S) or 0 x 0 for none. Adds the
  /// parameter gradients; returns dx (input x S L), or an empty matrix
  /// when need_dx is false. dh0(), dc0() then hold the initial state's gradient.
  In<T> backward(In<T> dh, In<T> dh_n, In<T> dc_n, ThreadPool& pool, bool need_dx = true) {
    const int S = s_, L = l_, H = h_, G = 4 * H;
    if (dh.rows() != H || dh.cols() != Index(S) * L) throw ConfigError("LSTM: output gradient of the wrong size");
    const auto gates = gates_.view();
    const auto cs = cs_.view();
    const auto tc = tanh_c_.view();
    auto dg = dg_.resize(G, Index(S) * L);
    auto dh_next = dh_next_.resize(H, S);
    auto dc_next = dc_next_.resize(H, S);
    set_initial(dh_next, dh_n, "dh_n");
    set_initial(dc_next, dc_n, "dc_n");
    auto dhl = tmp_h_.resize(H, S);
    auto dc = tmp_c_.resize(H, S);
    const auto whh = Whh();
    for (int l = L - 1; l >= 0; --l) {
      const auto ga = gates.middleCols(Index(l) * S, S).array();
      const auto i = ga.topRows(H), f = ga.middleRows(H, H), g = ga.middleRows(2 * H, H), o = ga.bottomRows(H);
      const auto t = tc.middleCols(Index(l) * S, S).array();
      dhl = ConstStepMap(dh.data() + Index(l) * dh.outerStride(), H, S, Eigen::OuterStride<>(dh.outerStride() * L)) +
            dh_next;
      dc = (dc_next.array() + dhl.array() * o * (T(1) - t.square())).matrix();
      auto d = dg.middleCols(Index(l) * S, S).array();
      d.topRows(H) = dc.array() * g * i * (T(1) - i);
      d.middleRows(H, H) = dc.array() * cs.middleCols(Index(l) * S, S).array() * f * (T(1) - f);
      d.middleRows(2 * H, H) = dc.array() * i * (T(1) - g.square());
      d.bottomRows(H) = dhl.array() * t * o * (T(1) - o);
      dc_next = (dc.array() * f).matrix();
      dh_next.noalias() = whh.transpose() * dg.middleCols(Index(l) * S, S);
    }
    // Over all steps at once: dW_hh from the step-major states before each step.
    Eigen::Map<RowMajor>(w_hh_.grad.data(), G, H).noalias() += dg * hs_.view().leftCols(Index(S) * L).transpose();
    const Vec<T> db = dg.rowwise().sum();
    b_ih_.grad += db;
    b_hh_.grad += db;
    // dW_ih and dx want the gate gradients in x's sequence-major order.
    auto dgs = dg_seq_.resize(G, Index(S) * L);
    for (int l = 0; l < L; ++l)
      StepMap(dgs.data() + Index(l) * G, G, S, Eigen::OuterStride<>(Index(G) * L)) = dg.middleCols(Index(l) * S, S);
    const auto x = x_.get();
    Eigen::Map<RowMajor>(w_ih_.grad.data(), G, in_).noalias() += dgs * x.transpose();
    if (!need_dx) return dx_.resize(in_, 0);
    auto dx = dx_.resize(in_, x.cols());
    pool.parallel_for(0, x.cols(), 256, [&](int, IndexRange r) {
      dx.middleCols(r.begin, r.size()).noalias() = Wih().transpose() * dgs.middleCols(r.begin, r.size());
    });
    return dx_.view();
  }
  In<T> backward(In<T> dh, ThreadPool& pool, bool need_dx = true) {
    return backward(dh, Mat<T>(), Mat<T>(), pool, need_dx);
  }

  /// The initial state's gradient after backward(), H x S.
  In<T> dh0() const { return dh_next_.view(); }
  In<T> dc0() const { return dc_next_.view(); }

 private:
  Eigen::Map<const RowMajor> Wih() const noexcept {
    return Eigen::Map<const RowMajor>(w_ih_.value.data(), 4 * h_, in_);
  }
  Eigen::Map<const RowMajor> Whh() const noexcept { return Eigen::Map<const RowMajor>(w_hh_.value.data(), 4 * h_, h_); }

  template <class Dst>
  void set_initial(Dst&& dst, In<T> given, const char* what) const {
    if (given.size() == 0) {
      dst.setZero();
      return;
    }
    if (given.rows() != dst.rows() || given.cols() != dst.cols())
      throw ConfigError(std::string("LSTM: ") + what + " must be " + std::to_string(dst.rows()) + " x " +
                        std::to_string(dst.cols()));
    dst = given;
  }

  int in_, h_;
  Param<T> w_ih_, w_hh_, b_ih_, b_hh_;
  int s_ = 0, l_ = 0;
  Saved<T> x_;
  Buffer<T> xg_, gates_, hs_, cs_, tanh_c_, out_;
  Buffer<T> dg_, dg_seq_, dh_next_, dc_next_, tmp_h_, tmp_c_, dx_;
};

}  // namespace midhmi::nn::train
