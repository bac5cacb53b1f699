#pragma once
// A guided recording (docs/console.md, "Guided recording"): the devices'
// live streams written to a recording file (docs/recording-format.md) as
// they arrive, while a protocol's cues tell the user what to do, and the
// cues' times become the file's labels. What `midhmi record` runs.
//
// The file is written by io::RecordingWriter in HDF5's SWMR mode, flushed
// about once a second, so a crash or a pulled cable loses at most the last
// second; stopping (Ctrl-C, RecordLimits::stop) closes it properly with
// every label completed so far. A stream silent for longer than
// GuidedRecorderOptions::pause_after_s pauses the cues (CueSchedule): the
// gap is kept in the file's notes and nothing of it is labelled.
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "midhmi/io/recording_file.hpp"
#include "midhmi/online/console.hpp"
#include "midhmi/online/guided_protocol.hpp"
#include "midhmi/online/stream_reader.hpp"
#include "midhmi/signal/onset_refinement.hpp"

namespace midhmi::online {

/// How a guided recording reads its devices and what it writes.
struct GuidedRecorderOptions {
  int emg_channels = 64;          ///< sEMG channels of the armband stream
  double emg_rate_hz = 2000;      ///< its nominal rate
  std::string emg_layout = "4x16";  ///< the electrodes' grid, written to the file ("" unknown)
  double imu_rate_hz = 400;       ///< the IMUs' nominal rate
  ReaderConfig reader;            ///< channels and rate are set from the above, the key from GuidedStreams
  double pause_after_s = 0.5;     ///< a stream silent this long pauses the cues
  /// Once closed, move the holds' boundaries to the sEMG's onsets and
  /// offsets (signal::refine_onsets; the file is then rewritten whole).
  bool refine_onsets = false;
  signal::OnsetOptions onsets;    ///< how, with refine_onsets
  io::RecordingInfo info;         ///< subject, session; device and notes are filled in
  /// The class names the file's labels index (a model's, to train it on
  /// the file); every class of the protocol must be among them (ConfigError
  /// naming the one that is not). Empty: the protocol's classes.
  std::vector<std::string> label_names;
};

/// The URLs of the streams (hand and forearm may be empty), and each link's key, if any.
struct GuidedStreams {
  /// The sEMG's, the hand IMU's and the forearm IMU's URLs.
  ///@{
  std::string emg, hand, forearm;
  ///@}
  /// Their keys (none: plain links).
  ///@{
  std::optional<LinkKey> emg_key, hand_key, forearm_key;
  ///@}
};

/// What a guided recording did.
struct GuidedResult {
  bool completed = false;          ///< every cue was done (not stopped early)
  /// Samples written, per stream.
  ///@{
  long emg_samples = 0, hand_imu_samples = 0, forearm_imu_samples = 0;
  ///@}
  long dropped = 0;                ///< rows not written: not later than the stream's previous one, or an IMU row without a quaternion
  std::vector<CueLabel> labels;    ///< the cues' (before any refinement)
  std::vector<signal::OnsetChange> onsets;  ///< with refine_onsets: what moved
  std::vector<CueGap> gaps;        ///< the pauses
  std::vector<std::string> messages;  ///< what the readers reported
};

/// Records a protocol from live streams into one file.
class GuidedRecorder {
 public:
  /// Opens the streams (midhmi::Error naming a URL that cannot be opened)
  /// and creates `out`.
  GuidedRecorder(GuidedProtocol protocol, const GuidedStreams& streams, const std::filesystem::path& out,
                 GuidedRecorderOptions options = {});
  ~GuidedRecorder();
  GuidedRecorder(const GuidedRecorder&) = delete;
  GuidedRecorder& operator=(const GuidedRecorder&) = delete;

  /// Shows the cues there too (and the sEMG energy and the links); it must outlive the recorder.
  void attach_console(Console& console) { console_ = &console; }
  /// Called whenever the cue shown changes, and at least four times a second (the terminal's view).
  void on_cue(std::function<void(const ConsoleCue&)> f) { on_cue_ = std::move(f); }
  /// Called with each problem a reader reports (one line each).
  void on_message(std::function<void(const std::string&)> f) { on_message_ = std::move(f); }
  /// Runs the protocol to its end or until `stop` is set, then closes the
  /// file (every sample received, every label completed).
  GuidedResult run(const std::atomic<bool>* stop = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Console* console_ = nullptr;
  std::function<void(const ConsoleCue&)> on_cue_;
  std::function<void(const std::string&)> on_message_;
};

}  // namespace midhmi::online
