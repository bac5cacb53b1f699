#pragma once
// The message a refusal carries, for tests that check what bad input is told.
#include <string>

#include "midhmi/core/error.hpp"

namespace midhmi::test {

/// The message of the InputError that `f()` throws, or "" when it throws none.
template <class F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace midhmi::test
