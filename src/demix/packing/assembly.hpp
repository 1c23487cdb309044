#pragma once
// A sphere assembly: the discrete elements before any mechanics, as struct of arrays.
#include <numbers>
#include <vector>

#include "demix/core/vec3.hpp"

namespace demix {

struct Assembly {
  std::vector<Vec3> center;    ///< sphere centres [m]
  std::vector<double> radius;  ///< sphere radii [m]
  std::vector<int> group;      ///< physical volume tag of the tet holding the centre (0: none)
  /// The meshed volume the spheres fill [m^3]; 0: not known. The DEs'
  /// masses are scaled to density x this volume (Particles::fromAssembly).
  double volume = 0;

  std::size_t size() const { return radius.size(); }
  /// The spheres' own volume, sum 4/3 pi R^3 [m^3].
  double sphereVolume() const {
    double v = 0;
    for (double r : radius) v += r * r * r;
    return 4.0 / 3.0 * std::numbers::pi * v;
  }
  void add(const Vec3& c, double r, int g) {
    center.push_back(c);
    radius.push_back(r);
    group.push_back(g);
  }
  bool operator==(const Assembly&) const = default;
};

}  // namespace demix
