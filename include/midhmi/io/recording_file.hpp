#pragma once
// Recordings on disk: one HDF5 file per session, laid out so that h5py and
// MATLAB read it as plainly as midhmi does (docs/recording-format.md).
//
// - read_recording() checks everything before it returns: the container,
//   format and version, every dtype and shape, lengths, finite values,
//   increasing timestamps, label ranges. Every error is an InputError naming
//   the file, the stream, the dataset and the row and column
//   ("s.h5: stream 'hand_imu': t[120] = 0.3 does not increase (t[119] = 0.3)").
// - write_recording() stores a whole Recording (path.partial, then renamed).
// - RecordingWriter streams a session as it is recorded, in chunks, so that a
//   file cut off mid-write (the recorder crashes or is killed) still reads
//   back up to the last flushed chunk.
#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "midhmi/io/recording.hpp"
#include "midhmi/core/imu.hpp"

namespace midhmi::io {

/// The root attribute `format` and the `version` this code reads and writes.
inline constexpr std::string_view kRecordingFormat = "midhmi-recording";
inline constexpr int kRecordingVersion = 2;  ///< the recording format version this code writes
/// The oldest version this code reads: version 1 named the IMU groups
/// `imu_hand` and `imu_forearm` (docs/recording-format.md, "Versions").
inline constexpr int kOldestRecordingVersion = 1;

/// The session's description: the root attributes besides format and version.
struct RecordingInfo {
  /// Who, which session, which device, and free-form notes.
  ///@{
  std::string subject, session, device, notes;
  ///@}
};

/// Reads and validates a recording file. A file whose writer did not close
/// it (cut off) is read up to the last row every dataset of a stream holds:
/// each such trim is reported in `warnings` (when given), never an error. A
/// closed file must be consistent: a length mismatch there is an InputError.
Recording read_recording(const std::filesystem::path& path, std::vector<std::string>* warnings = nullptr);

/// Writes a whole recording to `path + ".partial"` and renames it to `path`,
/// so that a failed write never leaves a half file under the real name.
/// Validates first (InputError, as read_recording() would say it);
/// midhmi::Error naming the file when it cannot be written.
void write_recording(const std::filesystem::path& path, const Recording& recording);

/// Replaces the root attribute `notes` of a closed recording file (what a
/// guided recording learns only at its end: the pauses of its cues);
/// midhmi::Error naming the file when it cannot be.
void rewrite_recording_notes(const std::filesystem::path& path, const std::string& notes);
/// The checks read_recording() makes on the data once loaded; `source`
/// names it in messages. InputError on the first problem.
void validate_recording(const Recording& recording, const std::filesystem::path& source);

/// The names of the streams present, in file order:
/// emg, hand_imu, forearm_imu, force, mocap, labels, truth.
std::vector<std::string> streams_in(const Recording& recording);

/// A stream the caller needs; InputError when absent, naming `source` and
/// what it has: "session3.h5: no stream 'forearm_imu' (the file has emg,
/// hand_imu, labels)".
const EmgStream& require_emg(const Recording& recording, const std::filesystem::path& source);
/// `name` is hand_imu or forearm_imu (ConfigError otherwise).
const ImuStream& require_imu(const Recording& recording, std::string_view name, const std::filesystem::path& source);
/// The force stream; InputError naming `source` and the streams it has when absent.
const ForceStream& require_force(const Recording& recording, const std::filesystem::path& source);
/// The motion capture stream; InputError naming `source` and the streams it has when absent.
const MocapStream& require_mocap(const Recording& recording, const std::filesystem::path& source);
/// The labels; InputError naming `source` and the streams it has when absent.
const LabelStream& require_labels(const Recording& recording, const std::filesystem::path& source);
/// The simulated truth; InputError naming `source` and the streams it has when absent.
const TruthStream& require_truth(const Recording& recording, const std::filesystem::path& source);

/// Writes a session as it arrives. First declare every stream (and write
/// the truth, if any); then append blocks of samples in any order. Appended
/// samples are kept in memory until a stream has a chunk's worth (about one
/// second of data), which is then written and flushed; labels are written
/// and flushed as they come; flush() writes and flushes everything appended
/// so far. From the first write or flush on, the file is in HDF5's SWMR
/// mode, which keeps it readable at every instant: if the process dies, the
/// file holds every stream up to its last flushed chunk. SWMR mode adds no
/// objects to a file, so nothing can be declared after that (ConfigError).
/// Files need HDF5 1.10 or newer to read.
///
/// Argument errors (an undeclared stream, shapes that disagree) are
/// ConfigError; bad values (a rate, a layout, samples that are not finite,
/// timestamps that do not increase) are InputError, worded as the reader
/// words them, and nothing of a rejected block is kept; a failed write is
/// midhmi::Error. Use from one thread at a time; a moved-from writer may
/// only be destroyed or assigned to.
class RecordingWriter {
 public:
  /// Creates (or replaces) `path` and writes the root attributes.
  RecordingWriter(const std::filesystem::path& path, const RecordingInfo& info);
  /// Closes the file if close() was not called, ignoring errors: call
  /// close() to learn about them.
  ~RecordingWriter();
  /// Moves the open file; the moved-from writer may only be destroyed or assigned.
  RecordingWriter(RecordingWriter&&) noexcept;
  /// Moves the open file; the moved-from writer may only be destroyed or assigned.
  RecordingWriter& operator=(RecordingWriter&&) noexcept;

  /// `layout` "rows x columns" such as "4x16", or empty; `pitch_mm` 0 when unknown.
  void declare_emg(int channels, double rate_hz, std::string layout = {}, double pitch_mm = 0.0);
  /// `name` is hand_imu or forearm_imu; acc, gyro, quat say which parts the device gives.
  void declare_imu(std::string_view name, double rate_hz, GravityMode gravity, bool acc, bool gyro, bool quat);
  /// Declares the force stream (N), nominal rate in Hz.
  void declare_force(double rate_hz);
  /// Declares the motion capture stream (world_p_hand m, world_q_hand), nominal rate in Hz.
  void declare_mocap(double rate_hz);
  /// The gesture names that label indices refer to.
  void declare_labels(std::vector<std::string> names);
  /// Simulated ground truth, written at once; before the first append.
  void write_truth(const TruthStream& truth);
  /// declare_labels(labels.names) (unless declared with the same names), then append_labels(all).
  void write_labels(const LabelStream& labels);

  /// N timestamps and an N x C block.
  void append_emg(std::span<const double> t, const Eigen::Ref<const Rows<float>>& data);
  /// N timestamps and N x 3, N x 3, N x 4 blocks; a part not declared takes an empty (0-row) matrix.
  void append_imu(std::string_view name, std::span<const double> t, const Eigen::Ref<const Rows<double>>& acc,
                  const Eigen::Ref<const Rows<double>>& gyro, const Eigen::Ref<const Rows<double>>& quat);
  /// N timestamps and N forces (N).
  void append_force(std::span<const double> t, std::span<const double> value);
  /// N timestamps, an N x 3 block of positions (m) and an N x 4 block of quaternions (w, x, y, z).
  void append_mocap(std::span<const double> t, const Eigen::Ref<const Rows<double>>& position,
                    const Eigen::Ref<const Rows<double>>& quat);
  /// Label intervals [t_start, t_end) with indices into the declared names.
  void append_labels(std::span<const double> t_start, std::span<const double> t_end, std::span<const int> gesture);

  /// Everything appended so far is in the file and survives the process
  /// dying. (The data is then in the operating system's cache; after a
  /// power cut the disk may hold its pages in any order, which no HDF5 mode
  /// guards against.)
  void flush();
  /// Writes what is left and closes the file; the object is then inert.
  void close();

  const std::filesystem::path& path() const noexcept;  ///< the file being written

 private:
  struct Impl;
  enum class Mode { streaming, whole };
  RecordingWriter(const std::filesystem::path& path, const RecordingInfo& info, Mode mode);
  friend void write_recording(const std::filesystem::path& path, const Recording& recording);
  std::unique_ptr<Impl> impl_;
};

}  // namespace midhmi::io
