#pragma once
// Checking the message of a rejected input, for the tests of every module.

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace vsg::testing {

/// Calls `f()`; adds a test failure unless it throws std::invalid_argument whose what()
/// contains `text`.
template <typename F>
void ExpectThrowsWith(F&& f, const std::string& text) {
  try {
    f();
    ADD_FAILURE() << "no exception, expected one with: " << text;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

/// Calls `f()` and returns the what() of the std::invalid_argument it throws, or
/// "<no std::invalid_argument thrown>" when it throws none (another exception propagates).
template <typename F>
std::string ThrownMessage(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no std::invalid_argument thrown>";
}

}  // namespace vsg::testing
