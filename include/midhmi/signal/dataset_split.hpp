#pragma once
// Splitting recordings into training, validation and test sets by session,
// never mixing windows of one session across sets (the paper: 3:1:1).
#include <string>
#include <vector>

namespace midhmi::signal {

/// The sessions of each set, as indices.
struct SessionSplit {
  /// Indices into the given sessions.
  ///@{
  std::vector<std::size_t> train, validation, test;
  ///@}
};

/// Sessions in the given order: the first 3/5 train, the next 1/5
/// validation, the rest test (rounded, each set at least one session).
/// InputError with fewer than 3 sessions.
SessionSplit split_sessions(const std::vector<std::string>& session_names, double train = 3, double validation = 1,
                            double test = 1);

}  // namespace midhmi::signal
