#pragma once
// All sphere pairs closer than factor x (R_I + R_J), through a cell grid.
// The same rule creates the cohesive links of the DEM.
#include <array>
#include <vector>

#include "demix/core/vec3.hpp"

namespace demix {

/// Pairs (i < j) with |c_i - c_j| < factor (r_i + r_j) + margin, sorted.
std::vector<std::array<int, 2>> findPairs(const std::vector<Vec3>& center, const std::vector<double>& radius,
                                          double factor, double margin = 0);

}  // namespace demix
