#include "midhmi/online/live_input.hpp"

namespace midhmi::online {

LiveInput::LiveInput(StreamRole role, const std::string& url, const ReaderConfig& config, Inbox& inbox)
    : reader_(role, url, config, inbox), emg_(reader_.emg_samples()), imu_(reader_.imu_samples()) {}

long LiveInput::collect() {
  const std::size_t produced = emg_ ? emg_->produced() : imu_->produced();
  const long published = long(produced - seen_);
  seen_ = produced;
  // Ended once the reader has and every sample it published has been taken
  // (its last samples were published before it said so).
  ended_ = reader_.ended() && empty();
  has_data_ = reader_.has_data();
  last_bytes_at_ = reader_.last_bytes_at();
  counters_ = reader_.counters();
  return published;
}

void LiveInput::pop_front() noexcept {
  if (emg_) emg_->pop();
  else imu_->pop();
  reader_.popped();
}

Pushed LiveInput::push_front(Decoder& d) noexcept {
  Pushed p;
  switch (role()) {
    case StreamRole::emg: {
      const EmgSample& s = *emg_->front();
      p.arrival = s.arrival;
      p.concealed = s.concealed;
      p.admission = d.push_emg(s.t, std::span<const float>(s.channels.data(), std::size_t(s.channels.size())));
      break;
    }
    case StreamRole::hand_imu: {
      const ImuReading& r = *imu_->front();
      p.arrival = r.arrival;
      p.admission = d.push_hand_imu(r.motion.t, r.motion.acc, r.motion.gyro, r.has_quat ? &r.quat : nullptr);
      break;
    }
    case StreamRole::forearm_imu: {
      const ImuReading& r = *imu_->front();
      p.arrival = r.arrival;
      p.admission = d.push_forearm_imu(r.motion.t, r.quat);
      break;
    }
  }
  pop_front();
  return p;
}

}  // namespace midhmi::online
