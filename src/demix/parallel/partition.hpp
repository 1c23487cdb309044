#pragma once
// Space split into as many parts as processes by recursive coordinate
// bisection (RCB): the longest side of a part's box is cut where the
// weights on either side are in proportion to the processes each side
// gets. Weights are the work of each DE (its links, say), not one per DE.
// The same input gives the same parts on every process.
#include <vector>

#include "demix/core/vec3.hpp"

namespace demix {

/// Per point, the part (0 to parts - 1) it falls in.
std::vector<int> bisectCoordinates(const std::vector<Vec3>& points, const std::vector<double>& weight, int parts);

}  // namespace demix
