#pragma once
// The evaluation part of the Myo Armband Dataset (Côté-Allard et al., IEEE
// TNSRE 2019; ../shared/data/myo-armband-evaluation/README.md):
// <subject>/<session>/classe_<i>.dat, int16 little-endian, 8 channels
// interleaved, raw MYO units (-128..127) at 200 Hz; file index i = 0..27 is
// four cycles of seven gestures, gesture = i % 7.
#include <filesystem>
#include <string>
#include <vector>

#include "midhmi/io/recording.hpp"

namespace midhmi::io {

/// The data set's gesture names, in label order (gesture = file index % 7).
const std::vector<std::string>& myo_dataset_gestures();

/// Seconds of silence inserted between two repetitions when they are
/// joined into one recording: longer than any window, so that no window
/// spans two repetitions, and reported as a gap.
inline constexpr double kMyoRepetitionGap = 1.0;

/// One subject's session (e.g. Male3/Test0) as one recording: the 28
/// repetitions in file order, each labelled with its gesture. InputError
/// naming the file (and byte offset) for missing files, a size that is not
/// whole 8-channel samples, or values outside -128..127.
Recording read_myo_session(const std::filesystem::path& session_dir, const std::string& subject,
                           const std::string& session);

/// Where one session of the data set lies.
struct MyoSessionPath {
  /// The subject and session names (e.g. "Male3", "Test0").
  ///@{
  std::string subject, session;
  ///@}
  std::filesystem::path dir;  ///< the session's folder
};

/// Every subject/session folder (with a classe_0.dat) of the data set, sorted; InputError when `root` is not a folder.
std::vector<MyoSessionPath> find_myo_sessions(const std::filesystem::path& root);

}  // namespace midhmi::io
