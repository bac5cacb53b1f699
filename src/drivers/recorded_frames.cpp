#include "midhmi/drivers/recorded_frames.hpp"

#include <algorithm>
#include <cmath>

#include "midhmi/core/error.hpp"
#include "midhmi/drivers/armband_stream.hpp"
#include "midhmi/drivers/byte_order.hpp"
#include "midhmi/drivers/lpbus.hpp"

namespace midhmi::drivers {
namespace {

namespace arm = armband;
namespace lp = lpbus;

std::uint64_t to_ns(double t, const std::string& name) {
  if (!(t >= 0) || !std::isfinite(t)) throw InputError(name + ": sample time " + std::to_string(t) + " s cannot be sent (device times start at 0)");
  return std::uint64_t(std::llround(t * 1e9));
}

class EmgFrames final : public FrameGenerator {
 public:
  EmgFrames(const io::EmgStream& s, int block, std::string name)
      : s_(s), block_(std::size_t(block)), name_(std::move(name)), period_ns_(std::uint32_t(std::llround(1e9 / s.rate_hz))) {
    if (block < 1 || block > 1024) throw ConfigError("sEMG frames of " + std::to_string(block) + " samples: the block must be 1..1024");
    if (s.channels() < 1 || s.channels() > 1024) throw InputError(name_ + ": " + std::to_string(s.channels()) + " channels cannot be sent");
    // Count the frames once, with the same splitting rule as next().
    for (std::size_t i = 0; i < s_.size(); i += run(i)) ++frames_;
  }
  bool done() const noexcept override { return i_ >= s_.size(); }
  double next_send_t() const noexcept override { return s_.t[i_ + run(i_) - 1]; }
  long data_frames() const noexcept override { return frames_; }

  void next(RecordedFrame& f) override {
    const std::size_t n = run(i_);
    arm::Header h;
    h.kind = arm::StreamKind::emg;
    h.stream_id = 0;
    h.sequence = std::uint32_t(index_);
    h.device_time_ns = to_ns(s_.t[i_], name_);
    h.sample_period_ns = n > 1 ? period_ns_ : 0;
    h.samples = std::uint16_t(n);
    h.channels = std::uint16_t(s_.channels());
    h.format = arm::SampleFormat::float32;
    h.scale = 1.0f;
    payload_.resize(h.payload_size());
    std::uint8_t* p = payload_.data();
    for (std::size_t k = 0; k < n; ++k)
      for (int c = 0; c < s_.channels(); ++c, p += 4) store_f32(p, s_.data(Eigen::Index(i_ + k), c));
    f.bytes = arm::encode_frame(h, payload_);
    f.first_t = s_.t[i_];
    f.send_t = s_.t[i_ + n - 1];
    f.index = index_++;
    i_ += n;
  }

 private:
  // Samples from i that fit one frame: at most block_, on the first one's
  // time grid to within 1 us (else the receiver would see other times).
  std::size_t run(std::size_t i) const noexcept {
    const std::size_t end = std::min(s_.size(), i + block_);
    std::size_t n = 1;
    for (; i + n < end; ++n)
      if (std::abs(s_.t[i + n] - s_.t[i] - double(n) * period_ns_ * 1e-9) > 1e-6) break;
    return n;
  }

  const io::EmgStream& s_;
  std::size_t block_;
  std::string name_;
  std::uint32_t period_ns_;
  std::size_t i_ = 0;
  long index_ = 0, frames_ = 0;
  std::vector<std::uint8_t> payload_;
};

class LpbusFrames final : public FrameGenerator {
 public:
  LpbusFrames(const io::ImuStream& s, std::string name) : s_(s), name_(std::move(name)) {
    const auto hz = std::uint32_t(std::lround(s.rate_hz));
    if (std::find(lp::kStreamFrequencies.begin(), lp::kStreamFrequencies.end(), hz) == lp::kStreamFrequencies.end() ||
        std::abs(s.rate_hz - hz) > 1e-6 * hz)
      throw InputError(name_ + ": an IMU at " + std::to_string(s.rate_hz) +
                       " Hz cannot be sent as LP-BUS (the sensor streams at 5, 10, 25, 50, 100, 200 or 400 Hz)");
    std::vector<lp::Field> fields;
    if (s.has_gyro()) fields.push_back(lp::Field::gyro);
    if (s.has_acc()) fields.push_back(lp::Field::acc);
    if (s.has_quat()) fields.push_back(lp::Field::quaternion);
    if (fields.empty()) throw InputError(name_ + ": no acc, gyro or quat to send");
    config_ = fields.size() == 3   ? lp::Config::make({fields[0], fields[1], fields[2]}, hz, false)
              : fields.size() == 2 ? lp::Config::make({fields[0], fields[1]}, hz, false)
                                   : lp::Config::make({fields[0]}, hz, false);
  }
  bool done() const noexcept override { return i_ >= s_.size(); }
  double next_send_t() const noexcept override { return config_sent_ ? s_.t[i_] : s_.t[0]; }
  long data_frames() const noexcept override { return long(s_.size()); }
  const lp::Config& config() const noexcept { return config_; }

  void next(RecordedFrame& f) override {
    if (!config_sent_) {  // what the sensor answers to GET_CONFIG: the receiver learns the layout from it
      std::uint8_t reg[4];
      store_u32(reg, config_.register_value());
      f.bytes = lp::encode_frame(lp::kDefaultSensorId, std::uint16_t(lp::Command::get_config), reg);
      f.send_t = f.first_t = s_.t[0];
      f.index = -1;
      config_sent_ = true;
      return;
    }
    const Eigen::Index r = Eigen::Index(i_);
    sample_.config = config_;
    const double t = s_.t[i_];
    if (!(t >= 0) || !std::isfinite(t)) throw InputError(name_ + ": sample time " + std::to_string(t) + " s cannot be sent");
    sample_.timestamp_ticks = std::uint32_t(std::llround(t * lp::kTicksPerSecond));
    if (s_.has_gyro())
      for (int k = 0; k < 3; ++k) sample_.get(lp::Field::gyro)[std::size_t(k)] = s_.gyro(r, k);
    if (s_.has_acc())
      for (int k = 0; k < 3; ++k) sample_.get(lp::Field::acc)[std::size_t(k)] = s_.acc(r, k);
    if (s_.has_quat())
      for (int k = 0; k < 4; ++k) sample_.get(lp::Field::quaternion)[std::size_t(k)] = s_.quat(r, k);
    f.bytes = lp::encode_frame(lp::kDefaultSensorId, std::uint16_t(lp::Command::get_sensor_data), lp::encode_data(sample_, config_));
    f.send_t = f.first_t = t;
    f.index = long(i_++);
  }

 private:
  const io::ImuStream& s_;
  std::string name_;
  lp::Config config_;
  lp::Sample sample_;
  bool config_sent_ = false;
  std::size_t i_ = 0;
};

}  // namespace

std::unique_ptr<FrameGenerator> emg_frames(const io::EmgStream& s, int block, const std::string& name) {
  return std::make_unique<EmgFrames>(s, block, name);
}

std::unique_ptr<FrameGenerator> lpbus_frames(const io::ImuStream& s, const std::string& name) {
  return std::make_unique<LpbusFrames>(s, name);
}

}  // namespace midhmi::drivers
