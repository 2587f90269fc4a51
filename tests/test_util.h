// Helpers shared by the tests.
#pragma once

#include <exception>
#include <string>

namespace taskff {
namespace testing_util {

/// The message of the exception f() throws, or "(no error)".
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace testing_util
}  // namespace taskff
