#include "demix/geometry/pair_search.hpp"

#include <algorithm>

#include "demix/geometry/cell_grid.hpp"

namespace demix {

std::vector<std::array<int, 2>> findPairs(const std::vector<Vec3>& center, const std::vector<double>& radius,
                                          double factor, double margin) {
  std::vector<std::array<int, 2>> pairs;
  if (center.empty()) return pairs;
  Box3 box;
  for (const auto& c : center) box.extend(c);
  double rmax = *std::max_element(radius.begin(), radius.end());
  // Packings need fewer cells than spheres; a sparse cloud gets larger cells, the same pairs.
  CellGrid grid(box, 2 * factor * rmax + margin, std::max(4096.0, 8.0 * double(center.size())));
  grid.buildPoints(center);
  for (std::size_t i = 0; i < center.size(); ++i) {
    double reach = factor * (radius[i] + rmax) + margin;
    grid.forEachInBox(center[i] - Vec3::Constant(reach), center[i] + Vec3::Constant(reach), [&](int j) {
      if (j <= int(i)) return;
      double s = factor * (radius[i] + radius[j]) + margin;
      if ((center[i] - center[j]).squaredNorm() < s * s) pairs.push_back({int(i), j});
    });
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

}  // namespace demix
