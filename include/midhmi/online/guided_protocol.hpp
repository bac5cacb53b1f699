#pragma once
// A guided recording's protocol and its cues (docs/console.md, "Guided
// recording"): which gestures, how often, how long each is held and how
// long the rest between them lasts. `midhmi record` shows the cues and
// labels the recording from them, so that a new user's calibration needs
// no one to mark it.
//
// Protocol file (JSON):
//   {"name": "paper-grasps", "rest": "Re", "gestures": ["CG", "SG", ...],
//    "repetitions": 1, "hold_s": 4, "rest_s": 3, "lead_in_s": 5,
//    "description": "..."}
// The cues: a lead-in (rest), then per repetition each gesture held for
// hold_s followed by rest_s of rest. Every cue labels its own time: the
// lead-in and the rests with the rest class, a hold with its gesture.
//
// CueSchedule runs them on the session clock. When a stream drops out the
// cue in progress is abandoned (none of its time is labelled: part of a
// hold is no hold), the cues pause, the gap is kept, and once every stream
// delivers again the abandoned cue starts over from its beginning.
#include <filesystem>
#include <string>
#include <vector>

#include "midhmi/online/console.hpp"

namespace midhmi::online {

/// What a guided recording asks of its user.
struct GuidedProtocol {
  std::string name;                   ///< e.g. "paper-grasps"
  std::string description;            ///< one line for the user
  std::string rest = "Re";            ///< the rest class's name
  std::vector<std::string> gestures;  ///< one cycle's holds, in order
  int repetitions = 1;                ///< cycles
  double hold_s = 4.0;                ///< seconds each gesture is held
  double rest_s = 3.0;                ///< seconds of rest after each hold
  double lead_in_s = 5.0;             ///< seconds of rest before the first hold

  /// Parses a protocol file's text; InputError naming `source` and the
  /// field (missing, of the wrong type, out of range, a repeated gesture or
  /// the rest among the gestures).
  static GuidedProtocol parse(const std::string& text, const std::string& source);
  /// Reads and parses a file; InputError naming it.
  static GuidedProtocol load(const std::filesystem::path& path);
  /// A protocol file, or the name of one shipped with midhmi
  /// ("paper-grasps", "myo-dataset": protocols/NAME.json, installed in
  /// share/midhmi/protocols); InputError naming it when it is neither.
  static GuidedProtocol find(const std::string& name_or_path);
  /// The label classes: the rest first, then the gestures in protocol order.
  std::vector<std::string> classes() const;
  /// Holds in all (gestures x repetitions).
  int holds() const noexcept { return int(gestures.size()) * repetitions; }
  /// Seconds from the first cue to the end, without pauses.
  double duration_s() const noexcept;
  /// The protocol as JSON text (what a recording's notes keep).
  std::string to_json() const;
};

/// One cue of a protocol: what the user does, for how long.
struct Cue {
  ConsoleCue::State kind = ConsoleCue::State::lead_in;  ///< lead_in, hold or rest
  int label = 0;            ///< index into GuidedProtocol::classes()
  double duration_s = 0;    ///< seconds
  int hold = 0;             ///< holds up to and including this cue's (1-based for a hold)
};

/// The protocol's cues in order.
std::vector<Cue> cue_sequence(const GuidedProtocol& protocol);

/// A label interval [t_start, t_end) on the session clock.
struct CueLabel {
  /// Start and end, s.
  ///@{
  double t_start = 0, t_end = 0;
  ///@}
  int label = 0;  ///< index into GuidedProtocol::classes()
};

/// A time when a stream had dropped out and the cues waited.
struct CueGap {
  /// The data stopped at t_start (the cue in progress abandoned), and were back at t_end, s.
  ///@{
  double t_start = 0, t_end = 0;
  ///@}
  std::string cue;                ///< the cue that was abandoned (a class name)
};

/// The protocol's cues on a clock, paused while a stream is out.
class CueSchedule {
 public:
  /// A stream silent for longer than `pause_after_s` pauses the cues.
  explicit CueSchedule(GuidedProtocol protocol, double pause_after_s = 0.5);
  /// Moves the clock to `now` (seconds, increasing); `data_until` is the
  /// time up to which every stream has delivered (the oldest of their
  /// newest arrivals; -infinity before one of them has). The cues start
  /// once every stream delivers. A cue is complete only once the data
  /// cover its end; a silence longer than pause_after_s abandons the cue in
  /// progress, and the gap starts where the data stopped. Returns true when
  /// the cue shown changed (a new cue, a pause, a resume, the end).
  bool update(double now, double data_until);
  /// What the user sees now (`why_paused` says what dropped out, shown while paused).
  ConsoleCue cue(double now, const std::string& why_paused = {}) const;
  /// The label intervals of cues completed since the last call.
  std::vector<CueLabel> take_labels();
  /// Every cue has been completed.
  bool done() const noexcept { return next_ >= cues_.size(); }
  /// Waiting for the streams to start or to come back.
  bool paused() const noexcept { return paused_; }
  /// The pauses so far (the one in progress with t_end = when it was noticed, until the streams are back).
  const std::vector<CueGap>& gaps() const noexcept { return gaps_; }
  /// Every label interval given so far.
  const std::vector<CueLabel>& labels() const noexcept { return all_labels_; }
  /// As constructed.
  const GuidedProtocol& protocol() const noexcept { return protocol_; }

 private:
  GuidedProtocol protocol_;
  std::vector<std::string> classes_;
  std::vector<Cue> cues_;
  double pause_after_s_;
  std::size_t next_ = 0;       // the cue in progress (or next, while paused)
  double cue_start_ = 0;
  bool started_ = false, paused_ = true;
  std::vector<CueLabel> new_labels_, all_labels_;
  std::vector<CueGap> gaps_;
};

}  // namespace midhmi::online
