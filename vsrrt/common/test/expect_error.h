#pragma once
// A test helper for the project's one exception type: EXPECT_THROW with a check of what the message names.

#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"

/// Expects `statement` to throw vsrrt::Error whose message contains `fragment`.
#define EXPECT_THROW_WITH(statement, fragment)                                              \
  do {                                                                                      \
    try {                                                                                   \
      statement;                                                                            \
      ADD_FAILURE() << "no vsrrt::Error from " #statement;                                  \
    } catch (const ::vsrrt::Error& e) {                                                     \
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();       \
    }                                                                                       \
  } while (0)

namespace vsrrt::test {

/// The message of the vsrrt::Error that `f` throws, or "(nothing thrown)".
inline std::string Thrown(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

}  // namespace vsrrt::test
