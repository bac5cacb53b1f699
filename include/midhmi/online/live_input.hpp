#pragma once
// A live device stream as a merge input: the samples that a StreamReader
// thread delivers, queued in a fixed ring until the merge pushes them.
#include <memory>
#include <string>

#include "midhmi/online/input.hpp"
#include "midhmi/online/stream_reader.hpp"

namespace midhmi::online {

class LiveInput final : public Input {
 public:
  /// Opens the stream (midhmi::Error naming the URL when it cannot be); its
  /// thread starts with start().
  LiveInput(StreamRole role, const std::string& url, const ReaderConfig& config, Inbox& inbox);

  void start() { reader_.start(); }
  void stop() { reader_.stop(); }

  StreamRole role() const noexcept override { return reader_.role(); }
  const std::string& name() const noexcept override { return reader_.url(); }
  /// Under the inbox lock (the session holds it when it calls this).
  long collect() override;
  bool empty() const noexcept override { return queue_.empty(); }
  double front_t() const noexcept override { return queue_.front()[0]; }
  Pushed push_front(Decoder& decoder) noexcept override;
  bool ended() const noexcept override { return ended_; }
  double last_activity() const noexcept override { return last_bytes_at_; }
  bool has_data() const noexcept override { return has_data_; }

  /// The oldest queued sample as it arrived (kRowHeader layout), and its
  /// removal without a Decoder (tools that inspect a stream).
  const SampleRow& front_row() const noexcept { return queue_.front(); }
  void pop_front() noexcept { queue_.pop_front(); }
  /// The reader's counters as of the last collect().
  const ReaderCounters& counters() const noexcept { return counters_; }
  std::size_t queued() const noexcept { return queue_.size(); }

 private:
  StreamReader reader_;
  Inbox& inbox_;
  SampleRing queue_;
  std::vector<float> emg_;
  bool ended_ = false, has_data_ = false;
  double last_bytes_at_ = -1;
  ReaderCounters counters_;
};

}  // namespace midhmi::online
