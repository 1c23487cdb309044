#pragma once
// Small geometric vocabulary shared by every module.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace demix {

using Vec3 = Eigen::Vector3d;

/// Axis-aligned box [lo, hi] [m].
struct Box3 {
  Vec3 lo{Vec3::Constant(1e300)};
  Vec3 hi{Vec3::Constant(-1e300)};
  void extend(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  Vec3 size() const { return hi - lo; }
};

}  // namespace demix
