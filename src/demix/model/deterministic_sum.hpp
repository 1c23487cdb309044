#pragma once
// Sums over a store's entries that do not depend on the threads or the
// processes: each block of entries adds into an exact sum (core/exact_sum),
// and the blocks are merged exactly.
#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "demix/core/exact_sum.hpp"

namespace demix {

/// The exact sum of f(i) over [0, n).
template <class F>
ExactSum exactSum(std::size_t n, F&& f) {
  constexpr std::size_t kBlock = 4096;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  if (blocks <= 1) {
    ExactSum s;
    for (std::size_t i = 0; i < n; ++i) s.add(f(i));
    return s;
  }
  std::vector<ExactSum> partial(blocks);
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t end = std::min(n, (b + 1) * kBlock);
    for (std::size_t i = b * kBlock; i < end; ++i) partial[b].add(f(i));
  }
  ExactSum total;
  for (const ExactSum& s : partial) total.add(s);
  return total;
}

/// The same, rounded once.
template <class F>
double deterministicSum(std::size_t n, F&& f) {
  return exactSum(n, std::forward<F>(f)).value();
}

/// The same of the entries of `v`.
inline double deterministicSum(const std::vector<double>& v) {
  return deterministicSum(v.size(), [&](std::size_t i) { return v[i]; });
}

}  // namespace demix
