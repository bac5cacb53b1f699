#include "midhmi/train/augmentation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "midhmi/core/error.hpp"

namespace midhmi::train {

void AugmentOptions::validate() const {
  if (!(gain_sd >= 0 && gain_sd <= 2)) throw ConfigError("augmentation: the gain's sd must lie in [0, 2] (got " + std::to_string(gain_sd) + ")");
  if (!std::isfinite(noise_snr_db)) throw ConfigError("augmentation: the noise SNR must be a finite number of dB");
  if (!(shift_s >= 0 && shift_s <= 10)) throw ConfigError("augmentation: the time shift must lie in [0, 10] s (got " + std::to_string(shift_s) + ")");
  if (!(electrode_shift >= 0 && electrode_shift <= 1000))
    throw ConfigError("augmentation: the electrode shift must be a non-negative number of electrodes (got " +
                      std::to_string(electrode_shift) + ")");
  if (!(gain_field_sd >= 0 && gain_field_sd <= 2))
    throw ConfigError("augmentation: the gain field's sd must lie in [0, 2] (got " + std::to_string(gain_field_sd) + ")");
}

void gain_field(const double* coefficients, int columns, double* log_gain) {
  for (int j = 0; j < columns; ++j) {
    const double theta = 2.0 * std::numbers::pi * j / columns;
    double f = 0;
    for (int k = 1; k <= kGainFieldHarmonics; ++k)
      f += coefficients[2 * (k - 1)] * std::cos(k * theta) + coefficients[2 * (k - 1) + 1] * std::sin(k * theta);
    log_gain[j] = f;
  }
}

RingLayout ring_layout(const std::string& layout, int channels, const std::string& source) {
  if (layout.empty())
    throw InputError(source + ": the sEMG stream has no electrode 'layout' (rows x columns, e.g. '1x8'), which the electrode "
                              "shift augmentation needs");
  int rows = 0, columns = 0;
  char tail = 0;
  if (std::sscanf(layout.c_str(), "%dx%d%c", &rows, &columns, &tail) != 2 || rows < 1 || columns < 1)
    throw InputError(source + ": electrode layout '" + layout + "' is not 'rows x columns'");
  if (rows * columns != channels)
    throw InputError(source + ": electrode layout '" + layout + "' has " + std::to_string(rows * columns) + " electrodes, the sEMG " +
                     std::to_string(channels) + " channels");
  return {rows, columns};
}

void rotate_rings(const nn::Mat<float>& x, const RingLayout& rings, double electrodes, nn::Mat<float>& y) {
  const int n = rings.columns;
  y.resize(x.rows(), x.cols());
  // Column j takes the value at position j - electrodes around the ring:
  // between columns j - i0 and j - i0 - 1 (i0 = floor), weights 1 - f and f.
  const double i0 = std::floor(electrodes);
  const float f = float(electrodes - i0);
  const int shift = int(((long long)(i0) % n + n) % n);
  for (int r = 0; r < rings.rows; ++r)
    for (int j = 0; j < n; ++j) {
      const int a = r * n + (j - shift + n) % n, b = r * n + (j - shift - 1 + 2 * n) % n;
      y.row(r * n + j) = (1.0f - f) * x.row(a) + f * x.row(b);
    }
}

Augmenter::Augmenter(const AugmentOptions& options, std::uint64_t seed, double rate_hz) : o_(options), rng_(mix_seed(seed, 0xA06)) {
  o_.validate();
  max_shift_ = int(std::lround(o_.shift_s * rate_hz));
}

namespace {

// The window's first sample moved by `delta` where the moved window stays
// in the session, on valid samples of one label; the original otherwise.
// `rows` are the session's rows from `rows_first` on, reaching at least
// max_shift beyond the window on each side (or the session's ends).
std::size_t shifted_start(const signal::Window& w, int length, int delta, const io::Rows<float>& rows, std::size_t rows_first,
                          std::size_t session_size, const RowLayout& rl) {
  if (delta == 0) return w.first;
  const long first = long(w.first) + delta;
  if (first < 0 || first + length > long(session_size)) return w.first;
  for (long k = first; k < first + length; ++k) {
    const Eigen::Index i = Eigen::Index(k - long(rows_first));
    if (int(rows(i, rl.gesture())) != w.gesture || rows(i, rl.valid()) == 0.0f) return w.first;
  }
  return std::size_t(first);
}

}  // namespace

void Augmenter::fill_batch(const std::vector<WindowRef>& windows, std::size_t begin, std::size_t end, const nn::train::BatchLayout& l,
                           nn::Mat<float>& emg, nn::Mat<float>& quat) {
  if (!o_.active()) {
    train::fill_batch(windows, begin, end, l, emg, quat);
    return;
  }
  const int c = windows[begin].session->aligned->channels();
  const RowLayout rl{c};
  emg.setZero(c, l.cols());
  quat.setZero(4, l.cols());
  for (std::size_t i = begin; i < end; ++i) {
    const SessionData& s = *windows[i].session;
    const signal::Window& win = s.windows[windows[i].window];
    const int n = int(i - begin);
    // The draws of a window, always in this order: shift, rotation, gains,
    // gain field, noise (a kind that is off draws nothing).
    const int delta = max_shift_ > 0 ? int(rng_.below(std::uint64_t(2 * max_shift_ + 1))) - max_shift_ : 0;
    // The rows a shift can reach, read once.
    const std::size_t size = session_samples(s);
    const std::size_t lo = win.first > std::size_t(max_shift_) ? win.first - std::size_t(max_shift_) : 0;
    const std::size_t hi = std::min(size, win.first + std::size_t(l.t) + std::size_t(max_shift_));
    session_rows(s, lo, hi - lo, rows_);
    const std::size_t first = shifted_start(win, l.t, delta, rows_, lo, size, rl);
    const auto window_rows = rows_.middleRows(Eigen::Index(first - lo), l.t);
    window_ = window_rows.leftCols(c).transpose();
    const RingLayout rings = o_.needs_layout() ? ring_layout(s.layout, c, s.source) : RingLayout{};
    if (o_.electrode_shift > 0) {
      const double turn = rng_.uniform(-o_.electrode_shift, o_.electrode_shift);
      rotate_rings(window_, rings, turn, rotated_);
      window_.swap(rotated_);
    }
    if (o_.gain_sd > 0)
      for (int ch = 0; ch < c; ++ch) window_.row(ch) *= float(std::exp(o_.gain_sd * rng_.normal()));
    if (o_.gain_field_sd > 0) {
      // 2K coefficients of sd sd/sqrt(K): f has sd gain_field_sd at every angle.
      double coefficients[2 * kGainFieldHarmonics];
      for (double& a : coefficients) a = o_.gain_field_sd / std::sqrt(double(kGainFieldHarmonics)) * rng_.normal();
      log_gain_.resize(std::size_t(rings.columns));
      gain_field(coefficients, rings.columns, log_gain_.data());
      for (int r = 0; r < rings.rows; ++r)
        for (int j = 0; j < rings.columns; ++j) window_.row(r * rings.columns + j) *= float(std::exp(log_gain_[std::size_t(j)]));
    }
    if (o_.noise_snr_db != 0) {
      const double ratio = std::pow(10.0, -o_.noise_snr_db / 20.0);
      for (int ch = 0; ch < c; ++ch) {
        const double mean = window_.row(ch).cast<double>().mean();
        const double rms = std::sqrt((window_.row(ch).cast<double>().array() - mean).square().mean());
        const double sd = rms * ratio;
        for (int t = 0; t < l.t; ++t) window_(ch, t) += float(sd * rng_.normal());
      }
    }
    emg.middleCols(l.first(n), l.t) = window_;
    quat.middleCols(l.first(n), l.t) = window_rows.middleCols(rl.wrist(), 4).transpose();
  }
}

}  // namespace midhmi::train
