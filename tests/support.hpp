#pragma once
// Small helpers shared by the test programs.
#include <functional>
#include <string>

#include "demix/core/error.hpp"
#include "demix/model/model.hpp"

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

/// A model stepped by `dt`, checked against its critical step.
inline Model withStep(Model m, double dt) {
  m.decideTimeStep(dt, 1.0);
  return m;
}

}  // namespace demix::test_support
