#pragma once
// A sphere assembly: the discrete elements before any mechanics, as struct of arrays.
#include <vector>

#include "demix/core/vec3.hpp"

namespace demix {

struct Assembly {
  std::vector<Vec3> center;    ///< sphere centres [m]
  std::vector<double> radius;  ///< sphere radii [m]
  std::vector<int> group;      ///< physical volume tag of the tet holding the centre (0: none)

  std::size_t size() const { return radius.size(); }
  void add(const Vec3& c, double r, int g) {
    center.push_back(c);
    radius.push_back(r);
    group.push_back(g);
  }
  bool operator==(const Assembly&) const = default;
};

}  // namespace demix
