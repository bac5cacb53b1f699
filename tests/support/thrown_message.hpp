#pragma once
// The message a refusal carries, for the tests that check what bad input is
// told.
#include <string>

#include "midhmi/core/error.hpp"

namespace midhmi::test {

/// The message of the `E` that `f()` throws, or `none` when it throws no `E`
/// (an exception of another type goes on up, and fails the test).
template <class E = InputError, class F>
std::string thrown_message(F&& f, const std::string& none = "") {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return none;
}

}  // namespace midhmi::test
