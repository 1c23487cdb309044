#pragma once
// Small helpers shared by the test programs.
#include <omp.h>

#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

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

/// What a checkpoint of `m` holds (its group "model"), for writeCheckpoint
/// and readCheckpoint.
inline std::function<void(StateArchive&)> modelArchive(Model& m) {
  return [&m](StateArchive& a) {
    ArchiveGroup g(a, "model");
    m.archive(a);
  };
}

/// `run(threads)` on one thread and on two, and the numbers each gives
/// back: they must be the same bit for bit (the OpenMP rule of DESIGN.md).
inline void expectSameBitsOnOneAndTwoThreads(const std::function<std::vector<double>(int)>& run) {
  const int before = omp_get_max_threads();
  const std::vector<double> one = run(1), two = run(2);
  omp_set_num_threads(before);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i) ASSERT_EQ(one[i], two[i]) << "entry " << i;
}

}  // namespace demix::test_support
