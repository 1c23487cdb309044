#include "demix/geometry/cell_grid.hpp"

#include <algorithm>
#include <cmath>

#include "demix/core/error.hpp"

namespace demix {

CellGrid::CellGrid(const Box3& box, double cell, double maxCells) {
  DEMIX_ASSERT(cell > 0);
  Vec3 size = box.size();
  DEMIX_ASSERT(size.allFinite());
  // Cap the cell count so a tiny cell on a huge box cannot exhaust memory:
  // at most 4e5 cells along an axis (a needle of a box), maxCells in all.
  maxCells = std::min(maxCells, 6e7);
  cell = std::max(cell, size.maxCoeff() / 4e5);
  double volumeCells = (size.x() / cell + 3) * (size.y() / cell + 3) * (size.z() / cell + 3);
  if (volumeCells > maxCells) cell *= std::cbrt(volumeCells / maxCells);
  cell_ = cell;
  origin_ = box.lo - Vec3::Constant(cell);
  for (int a = 0; a < 3; ++a) dims_[a] = std::max(1, int(std::ceil(size[a] / cell)) + 2);
}

std::array<int, 3> CellGrid::cellOf(const Vec3& p) const {
  std::array<int, 3> c;
  for (int a = 0; a < 3; ++a) {
    double f = std::floor((p[a] - origin_[a]) / cell_);
    c[a] = int(std::clamp(f, -1.0, double(dims_[a])));
  }
  return c;
}

void CellGrid::clampRange(std::array<int, 3>& lo, std::array<int, 3>& hi) const {
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(lo[a], 0);
    hi[a] = std::min(hi[a], dims_[a] - 1);
  }
}

void CellGrid::build(const std::vector<Box3>& boxes) {
  start_.assign(n_cells() + 1, 0);
  auto visit = [&](auto&& f) {
    for (std::size_t n = 0; n < boxes.size(); ++n) {
      auto a = cellOf(boxes[n].lo), b = cellOf(boxes[n].hi);
      clampRange(a, b);
      for (int k = a[2]; k <= b[2]; ++k)
        for (int j = a[1]; j <= b[1]; ++j)
          for (int i = a[0]; i <= b[0]; ++i) f(flat(i, j, k), n);
    }
  };
  visit([&](std::size_t c, std::size_t) { ++start_[c + 1]; });
  for (std::size_t c = 0; c < n_cells(); ++c) start_[c + 1] += start_[c];
  items_.assign(start_.back(), 0);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  visit([&](std::size_t c, std::size_t n) { items_[fill[c]++] = std::int32_t(n); });
}

void CellGrid::buildPoints(const std::vector<Vec3>& points) {
  std::vector<Box3> boxes(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) boxes[i].lo = boxes[i].hi = points[i];
  build(boxes);
}

}  // namespace demix
