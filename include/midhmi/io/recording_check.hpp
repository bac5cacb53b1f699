#pragma once
// Reading a recording that is not the program's own (one copied off a
// device, a network, another lab) without letting it take the program
// down: libhdf5 1.10 itself can crash, or read out of bounds, on some
// damaged files (docs/recording-format.md, "Damaged files"), so the file is
// read once in a child process first. A file that crashes the child, or
// makes it run past its time, is refused by name as damaged; a file the
// child refuses is refused with the child's own message (the InputError
// read_recording() gives). The parent reads the file only once it passed.
//
// The check forks: it belongs at the start of a program, before it starts
// threads of its own (the child runs only the reader, but a lock another
// thread held at the fork stays held in the child).
#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "midhmi/io/recording.hpp"

namespace midhmi::io {

/// How long the child may take to read a file before it counts as damaged.
inline constexpr std::chrono::seconds kRecordingCheckTimeout{300};

/// Reads `path` with read_recording() in a child process. Returns when it
/// read; InputError with read_recording()'s message when it refused the file;
/// InputError "PATH: the file is damaged: ..." naming the signal when the
/// child crashed, or the time-out when it hung; midhmi::Error when no child
/// could be started.
void check_recording_in_child(const std::filesystem::path& path, std::chrono::seconds timeout = kRecordingCheckTimeout);

/// check_recording_in_child() with another check in the child instead of
/// read_recording() (for tests of the isolation itself: a check that
/// crashes, hangs or throws).
void check_in_child(const std::filesystem::path& path, const std::function<void()>& check, std::chrono::seconds timeout);

/// A recording that is not the program's own: checked in a child process,
/// then read (read_recording()'s warnings in `warnings` when given).
Recording read_untrusted_recording(const std::filesystem::path& path, std::vector<std::string>* warnings = nullptr);

}  // namespace midhmi::io
