#pragma once
// One stream as the session's merge sees it: a queue of samples in session
// time, which the merge pushes into the Decoder one at a time, oldest
// first, across the streams in time order (online::Session). A live device
// stream (LiveInput), a stream of a recording (RecordedInput) and a test's
// own samples all look alike here, so offline and online decoding share
// one merge.
#include <cmath>
#include <limits>

#include "midhmi/decoder.hpp"

namespace midhmi::online {

/// Which of the Decoder's inputs a stream feeds.
enum class StreamRole { emg, hand_imu, forearm_imu };
/// "emg", "hand_imu", "forearm_imu": the streams' one name, in keys, messages and files
/// (the flags spell it --emg, --hand-imu, --forearm-imu).
const char* role_name(StreamRole r) noexcept;

/// What pushing a sample did, with what the session records of it.
struct Pushed {
  /// The Decoder's verdict on the sample.
  Admission admission = Admission::accepted;
  /// Host time its bytes arrived (seconds of the session's clock); NaN for
  /// recorded samples, which have no arrival.
  double arrival = std::numeric_limits<double>::quiet_NaN();
  bool concealed = false;  ///< an sEMG sample repeated in place of a lost frame's
};

/// One stream feeding a Session: a live link or a recording's samples, merged by session time.
class Input {
 public:
  virtual ~Input() = default;
  /// Which Decoder push the samples go to.
  virtual StreamRole role() const noexcept = 0;
  /// Where the samples come from (a URL, a file), for messages.
  virtual const std::string& name() const noexcept = 0;

  /// Takes what has arrived since the last call into the queue (a live
  /// stream's samples from its reader thread); returns how many. Called by
  /// the session before each merge.
  virtual long collect() { return 0; }
  /// No sample queued now (more may come unless ended()).
  virtual bool empty() const noexcept = 0;
  /// Session time of the oldest queued sample (not empty()).
  virtual double front_t() const noexcept = 0;
  /// Pushes the oldest queued sample into `decoder` and removes it.
  virtual Pushed push_front(Decoder& decoder) noexcept = 0;
  /// No more samples will come (a closed link not reopened, a recording's end).
  virtual bool ended() const noexcept = 0;
  /// Host time of the newest bytes, -1 before any (for the hold on a
  /// stalled stream); recorded inputs never stall.
  virtual double last_activity() const noexcept { return -1; }
  /// Something has arrived, ever.
  virtual bool has_data() const noexcept { return true; }
};

}  // namespace midhmi::online
