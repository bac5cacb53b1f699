#include "midhmi/online/recorded_input.hpp"

#include <cmath>

#include "midhmi/core/error.hpp"

namespace midhmi::online {

namespace {

// The samples of one stream, read where they lie.
class RecordedInput : public Input {
 public:
  RecordedInput(StreamRole role, const std::vector<double>& t, std::string name) : role_(role), t_(t), name_(std::move(name)) {}
  StreamRole role() const noexcept override { return role_; }
  const std::string& name() const noexcept override { return name_; }
  bool empty() const noexcept override { return next_ >= t_.size(); }
  double front_t() const noexcept override { return t_[next_]; }
  bool ended() const noexcept override { return empty(); }
  Pushed push_front(Decoder& d) noexcept override {
    Pushed p;
    p.admission = push(d, next_);
    ++next_;
    return p;
  }

 protected:
  virtual Admission push(Decoder& d, std::size_t i) noexcept = 0;

 private:
  StreamRole role_;
  const std::vector<double>& t_;
  std::string name_;
  std::size_t next_ = 0;
};

class RecordedEmg final : public RecordedInput {
 public:
  RecordedEmg(const io::EmgStream& s, const std::string& source) : RecordedInput(StreamRole::emg, s.t, source + ":emg"), s_(s) {}

 private:
  Admission push(Decoder& d, std::size_t i) noexcept override {
    return d.push_emg(s_.t[i], std::span<const float>(s_.data.row(Eigen::Index(i)).data(), std::size_t(s_.channels())));
  }
  const io::EmgStream& s_;
};

class RecordedHand final : public RecordedInput {
 public:
  RecordedHand(const io::ImuStream& s, const std::string& source) : RecordedInput(StreamRole::hand_imu, s.t, source + ":hand_imu"), s_(s) {}

 private:
  Admission push(Decoder& d, std::size_t ih) noexcept override {
    const Eigen::Index i = Eigen::Index(ih);
    const Eigen::Vector3d acc = s_.acc.row(i).transpose(), gyro = s_.gyro.row(i).transpose();
    if (!s_.has_quat()) return d.push_hand_imu(s_.t[ih], acc, gyro);
    const Quatd q = Quatd::from_unit_wxyz(s_.quat(i, 0), s_.quat(i, 1), s_.quat(i, 2), s_.quat(i, 3));
    return d.push_hand_imu(s_.t[ih], acc, gyro, &q);
  }
  const io::ImuStream& s_;
};

class RecordedForearm final : public RecordedInput {
 public:
  RecordedForearm(const io::ImuStream& s, const std::string& source)
      : RecordedInput(StreamRole::forearm_imu, s.t, source + ":forearm_imu"), s_(s) {}

 private:
  Admission push(Decoder& d, std::size_t ih) noexcept override {
    const Eigen::Index i = Eigen::Index(ih);
    return d.push_forearm_imu(s_.t[ih], Quatd::from_unit_wxyz(s_.quat(i, 0), s_.quat(i, 1), s_.quat(i, 2), s_.quat(i, 3)));
  }
  const io::ImuStream& s_;
};

}  // namespace

std::vector<std::unique_ptr<Input>> recorded_inputs(const io::Recording& r, const Decoder& d, const std::string& source) {
  if (!r.emg) throw InputError(source + ": no stream 'emg'");
  if (r.emg->channels() != d.emg_channels())
    throw InputError(source + ": stream 'emg' has " + std::to_string(r.emg->channels()) + " channels, the model reads " +
                     std::to_string(d.emg_channels()));
  const double model_rate = d.emg_rate_hz();
  if (std::abs(r.emg->rate_hz - model_rate) > 1e-6 * model_rate)
    throw InputError(source + ": stream 'emg' is at " + std::to_string(r.emg->rate_hz) + " Hz, the model's windows at " +
                     std::to_string(model_rate) + " Hz");
  const bool hand = r.hand_imu && r.hand_imu->size() > 0, fore = r.forearm_imu && r.forearm_imu->has_quat();
  if (hand && (!r.hand_imu->has_acc() || !r.hand_imu->has_gyro()))
    throw InputError(source + ": stream 'hand_imu' needs 'acc' and 'gyro' for the hand pose");
  // In this order: on equal times the sEMG goes first, then the hand, then the forearm.
  std::vector<std::unique_ptr<Input>> in;
  in.push_back(std::make_unique<RecordedEmg>(*r.emg, source));
  if (hand) in.push_back(std::make_unique<RecordedHand>(*r.hand_imu, source));
  if (fore) in.push_back(std::make_unique<RecordedForearm>(*r.forearm_imu, source));
  return in;
}

}  // namespace midhmi::online
