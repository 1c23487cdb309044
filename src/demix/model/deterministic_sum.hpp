#pragma once
// Sum of f(i) over [0, n) in fixed blocks added in order: the same result
// on any number of threads.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace demix {

template <class F>
double deterministicSum(std::size_t n, F&& f) {
  constexpr std::size_t kBlock = 4096;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<double> partial(blocks, 0.0);
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < blocks; ++b) {
    double s = 0;
    const std::size_t end = std::min(n, (b + 1) * kBlock);
    for (std::size_t i = b * kBlock; i < end; ++i) s += f(i);
    partial[b] = s;
  }
  double total = 0;
  for (double s : partial) total += s;
  return total;
}

/// The same of the entries of `v`.
inline double deterministicSum(const std::vector<double>& v) {
  return deterministicSum(v.size(), [&](std::size_t i) { return v[i]; });
}

}  // namespace demix
