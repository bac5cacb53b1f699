#pragma once
// Training data: recordings aligned to the sEMG clock by the same code the
// Decoder uses (signal::align_session), cut into windows, with the
// normalisation range fitted on the training split only.
#include <memory>
#include <string>
#include <vector>

#include "midhmi/io/recording.hpp"
#include "midhmi/nn/train/batch.hpp"
#include "midhmi/signal/aligned_session.hpp"
#include "midhmi/signal/emg_range.hpp"
#include "midhmi/signal/windows.hpp"
#include "midhmi/train/session_rows.hpp"

namespace midhmi::train {

struct DatasetOptions {
  signal::AlignOptions align;             ///< preprocessing, wrist form, gaps; need_wrist / need_force
  signal::WindowTiming timing;            ///< 75 ms / 37.5 ms
  bool exclude_straddling = true;         ///< leave out windows across a label change (training labels stay clean)
  signal::EmgRangeOptions range;          ///< min/max or percentiles; the filters' settling is always left out
  /// Each training session's sEMG mapped by an affine map per channel so
  /// that its own range (the same quantiles) becomes the training split's:
  /// every person of a many-person training set then reaches the network
  /// normalised by their own range, as a new user's data will be when the
  /// model is adapted to them (the normalisation is refitted there).
  bool per_recording_range = false;
  /// Where the sessions' rows go once their windows are cut (nullptr: they
  /// stay in memory). With a scratch file a session in memory is its
  /// names and windows only, and build_dataset holds one recording's
  /// rows at a time: the same windows, the same values, read back a
  /// window at a time (session_rows.hpp).
  std::shared_ptr<ScratchFile> scratch;
};

struct SessionData {
  std::string source;
  std::string layout;                     ///< the recording's electrode layout ("1x8", "4x16"; empty: unknown)
  /// Shared by a session's training and tail windows. Spilled: the names,
  /// rate and gaps only (its emg has 0 rows and the session's columns).
  std::shared_ptr<const signal::AlignedSession> aligned;
  std::shared_ptr<const SpilledRows> spilled;  ///< the rows in the scratch file; nullptr: in `aligned`
  std::vector<signal::Window> windows;
};

/// The session's sEMG samples.
std::size_t session_samples(const SessionData& s) noexcept;
/// Rows [first, first + count) of the session (session_rows.hpp's layout),
/// from memory or its scratch file, into `out`.
void session_rows(const SessionData& s, std::size_t first, std::size_t count, io::Rows<float>& out);

struct Dataset {
  std::vector<SessionData> train, validation, test;
  signal::EmgRange range;                 ///< from the training split
  signal::WindowSamples samples;
  int channels = 0;
  double rate_hz = 0;
  std::vector<std::string> classes;       ///< the label names, the same in every recording
};

/// A recording for build_dataset_of: in memory, or with its samples left in
/// its file, which is then read whole when its turn comes, aligned and
/// released before the next (one recording's samples in memory at a time).
struct RecordingInput {
  const io::Recording* recording = nullptr;  ///< its streams; without sample_file, the sEMG samples too
  std::filesystem::path sample_file;            ///< not empty: the file to read the recording from again
};

/// InputError naming the recording when the recordings disagree (channels,
/// rate, label names) or the training split holds no window. `sources`
/// names the recordings in order (train, then validation, then test).
///
/// With no validation recordings and `validation_tail` > 0, the tail of
/// every labelled segment of every training session (that fraction of its
/// windows, the last ones) is held out for model selection: every gesture
/// is in the validation split, and the training windows of a segment end
/// before its tail begins, so no sample is in both.
Dataset build_dataset_of(const std::vector<RecordingInput>& train, const std::vector<RecordingInput>& validation,
                         const std::vector<RecordingInput>& test, const std::vector<std::string>& sources,
                         const DatasetOptions& options, double validation_tail = 0.0);
/// The same, every recording in memory.
Dataset build_dataset(const std::vector<const io::Recording*>& train, const std::vector<const io::Recording*>& validation,
                      const std::vector<const io::Recording*>& test, const std::vector<std::string>& sources,
                      const DatasetOptions& options, double validation_tail = 0.0);

/// One window of one session.
struct WindowRef {
  const SessionData* session = nullptr;
  std::size_t window = 0;
};

/// Every window of a split.
std::vector<WindowRef> all_windows(const std::vector<SessionData>& split);

/// Copies the windows into batch matrices of the given layout: sEMG
/// (channels rows) and wrist quaternions (4 rows), zero outside the windows.
void fill_batch(const std::vector<WindowRef>& windows, std::size_t begin, std::size_t end, const nn::train::BatchLayout& layout,
                nn::Mat<float>& emg, nn::Mat<float>& quat);

/// Windows per class of a split, for class weights.
std::vector<long> class_counts(const std::vector<WindowRef>& windows, std::size_t classes);

}  // namespace midhmi::train
