#pragma once
// Small helpers shared by the test programs.
#include <functional>
#include <string>

#include "demix/core/error.hpp"

namespace demix::test_support {

/// The message of the InputError that f throws, or "(no error)".
inline std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace demix::test_support
