#pragma once
// A live device stream as a merge input: the samples a StreamReader thread
// publishes in its ring, pushed from there into the Decoder by the merge
// (the session's thread is the ring's one consumer).
#include <memory>
#include <string>

#include "midhmi/online/input.hpp"
#include "midhmi/online/stream_reader.hpp"

namespace midhmi::online {

/// A live stream (a StreamReader's thread) as a Session input.
class LiveInput final : public Input {
 public:
  /// Opens the stream (midhmi::Error naming the URL when it cannot be); its
  /// thread starts with start().
  LiveInput(StreamRole role, const std::string& url, const ReaderConfig& config, Inbox& inbox);

  /// Starts the reader's thread.
  void start() { reader_.start(); }
  /// Stops and joins the reader's thread (the queue keeps what arrived).
  void stop() { reader_.stop(); }

  /// As constructed.
  StreamRole role() const noexcept override { return reader_.role(); }
  const std::string& name() const noexcept override { return reader_.url(); }
  /// Under the inbox lock (the session holds it when it calls this): the
  /// reader's state, and how many samples it published since the last call.
  long collect() override;
  /// No sample queued now.
  bool empty() const noexcept override { return emg_ ? emg_->empty() : imu_->empty(); }
  double front_t() const noexcept override { return emg_ ? emg_->front()->t : imu_->front()->motion.t; }
  Pushed push_front(Decoder& decoder) noexcept override;
  bool ended() const noexcept override { return ended_; }
  double last_activity() const noexcept override { return last_bytes_at_; }
  bool has_data() const noexcept override { return has_data_; }

  /// The oldest queued sample of an sEMG stream (not empty()), and its
  /// removal without a Decoder, for tools that inspect a stream.
  const EmgSample& front_emg() const noexcept { return *emg_->front(); }
  /// The oldest queued sample of an IMU stream (not empty()).
  const ImuReading& front_imu() const noexcept { return *imu_->front(); }
  /// Drops the oldest queued sample.
  void pop_front() noexcept;
  /// The reader's counters as of the last collect().
  const ReaderCounters& counters() const noexcept { return counters_; }
  /// Samples queued, not yet pushed.
  std::size_t queued() const noexcept { return emg_ ? emg_->size() : imu_->size(); }

 private:
  StreamReader reader_;
  EmgRing* emg_;  // the reader's ring of the stream's role; the other is nullptr
  ImuRing* imu_;
  std::size_t seen_ = 0;  // samples the reader had published at the last collect()
  bool ended_ = false, has_data_ = false;
  double last_bytes_at_ = -1;
  ReaderCounters counters_;
};

}  // namespace midhmi::online
