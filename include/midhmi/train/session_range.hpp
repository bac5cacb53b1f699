#pragma once
// The normalisation range of training sessions wherever their rows are:
// in memory it is signal::fit_emg_range itself; spilled to a scratch file
// the same figures are computed from a few passes over the file, in fixed
// memory (the quantiles exactly, by selecting the order statistics on the
// floats' bits, not by a sketch), so that spilling changes no byte of a model.
#include <vector>

#include "midhmi/signal/emg_range.hpp"
#include "midhmi/train/dataset.hpp"

namespace midhmi::train {

/// signal::fit_emg_range over the sessions' valid samples (each session's
/// first `skip_samples`, at most half of it, left out), whether they are in
/// memory or spilled. All sessions in memory, or all spilled.
signal::EmgRange fit_session_range(const std::vector<const SessionData*>& sessions, const signal::EmgRangeOptions& options);

}  // namespace midhmi::train
