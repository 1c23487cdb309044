#pragma once
// Uniform cell grid over a box, in CSR form: items binned by cell once,
// then queried by neighbourhood. Used for tets, boundary faces and spheres.
#include <array>
#include <cstdint>
#include <vector>

#include "demix/core/vec3.hpp"

namespace demix {

class CellGrid {
 public:
  CellGrid() = default;
  /// Grid over `box` (padded by one cell) with cells of edge >= `cell`.
  /// `maxCells` bounds the grid (cells grow past `cell` to keep within it):
  /// a few points spread far apart need no more cells than points.
  CellGrid(const Box3& box, double cell, double maxCells = 6e7);

  double cellSize() const { return cell_; }
  std::array<int, 3> cellOf(const Vec3& p) const;
  std::size_t flat(int i, int j, int k) const { return (std::size_t(k) * dims_[1] + j) * dims_[0] + i; }
  std::array<int, 3> dims() const { return dims_; }
  std::size_t n_cells() const { return std::size_t(dims_[0]) * dims_[1] * dims_[2]; }
  /// Clamp a cell index range to the grid.
  void clampRange(std::array<int, 3>& lo, std::array<int, 3>& hi) const;

  /// Bin items by the cells their boxes [lo_i, hi_i] overlap.
  void build(const std::vector<Box3>& itemBoxes);
  /// Bin points (one cell each).
  void buildPoints(const std::vector<Vec3>& points);

  /// Items of one cell (after build).
  const std::int32_t* begin(std::size_t c) const { return items_.data() + start_[c]; }
  const std::int32_t* end(std::size_t c) const { return items_.data() + start_[c + 1]; }

  /// Calls f(item) for each item binned in a cell overlapping [lo, hi].
  /// Items spanning several cells may be visited more than once.
  template <class F>
  void forEachInBox(const Vec3& lo, const Vec3& hi, F&& f) const {
    auto a = cellOf(lo), b = cellOf(hi);
    clampRange(a, b);
    for (int k = a[2]; k <= b[2]; ++k)
      for (int j = a[1]; j <= b[1]; ++j)
        for (int i = a[0]; i <= b[0]; ++i) {
          std::size_t c = flat(i, j, k);
          for (auto it = begin(c); it != end(c); ++it) f(*it);
        }
  }

 private:
  Vec3 origin_{Vec3::Zero()};
  double cell_ = 1;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<std::uint32_t> start_;
  std::vector<std::int32_t> items_;
};

}  // namespace demix
