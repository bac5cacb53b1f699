#include "midhmi/online/live_input.hpp"

namespace midhmi::online {

LiveInput::LiveInput(StreamRole role, const std::string& url, const ReaderConfig& config, Inbox& inbox)
    : reader_(role, url, config, inbox),
      inbox_(inbox),
      queue_(config.queue_samples, SampleRow(row_width(role, config.emg_channels))),
      emg_(std::size_t(role == StreamRole::emg ? config.emg_channels : 0)) {}

long LiveInput::collect() {
  SampleRing& in = reader_.incoming();
  long moved = 0;
  while (!in.empty() && !queue_.full()) {
    queue_.push_back() = in.front();
    in.pop_front();
    ++moved;
  }
  if (moved > 0) inbox_.room.notify_all();
  ended_ = reader_.ended() && in.empty();
  has_data_ = reader_.has_data();
  last_bytes_at_ = reader_.last_bytes_at();
  counters_ = reader_.counters();
  return moved;
}

Pushed LiveInput::push_front(Decoder& d) noexcept {
  const SampleRow& r = queue_.front();
  Pushed p;
  p.arrival = r[1];
  p.concealed = r[2] != 0;
  switch (role()) {
    case StreamRole::emg:
      for (std::size_t c = 0; c < emg_.size(); ++c) emg_[c] = float(r[kRowHeader + c]);
      p.admission = d.push_emg(r[0], emg_);
      break;
    case StreamRole::hand: {
      const Eigen::Vector3d acc(r[kRowHeader], r[kRowHeader + 1], r[kRowHeader + 2]);
      const Eigen::Vector3d gyro(r[kRowHeader + 3], r[kRowHeader + 4], r[kRowHeader + 5]);
      const Quatd q = Quatd::from_unit_wxyz(r[kRowHeader + 6], r[kRowHeader + 7], r[kRowHeader + 8], r[kRowHeader + 9]);
      p.admission = d.push_hand_imu(r[0], acc, gyro, r[2] != 0 ? &q : nullptr);
      p.concealed = false;
      break;
    }
    case StreamRole::forearm:
      p.admission = d.push_forearm_imu(r[0], Quatd::from_unit_wxyz(r[kRowHeader + 6], r[kRowHeader + 7], r[kRowHeader + 8], r[kRowHeader + 9]));
      p.concealed = false;
      break;
  }
  queue_.pop_front();
  return p;
}

}  // namespace midhmi::online
