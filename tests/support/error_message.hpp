#pragma once
// The message of the error a call throws, so tests can compare whole messages.

#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "dodge/core/error.hpp"

namespace dodge::testing_support {

// The message of the `E` that `call` throws; a test failure when it throws none.
template <typename E, typename Call>
std::string errorMessage(Call&& call) {
  try {
    call();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected the call to throw, but it threw nothing";
  return {};
}

// The message of the InputError that `load` throws; a test failure when it throws none.
template <typename Load>
std::string inputError(Load&& load) {
  return errorMessage<InputError>(std::forward<Load>(load));
}

}  // namespace dodge::testing_support
