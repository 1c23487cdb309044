#pragma once
// Macroscopic strain of a DE sample: the affine displacement field
// u(x0) = G (x0 - c) + b fitted by least squares to the DE displacements,
// not read from one pair of points.
#include <Eigen/Core>
#include <vector>

#include "demix/dem/particles.hpp"

namespace demix {

struct StrainFit {
  Eigen::Matrix3d gradient;  ///< G = du/dx0 [-]
  Eigen::Matrix3d strain;    ///< (G + G^T) / 2 [-]
  std::size_t used = 0;      ///< particles in the fit
};

/// Fit over particles with include[i] != 0 (all when include is empty).
/// Throws InputError if fewer than 4 particles or they are coplanar.
StrainFit fitStrain(const Particles& p, const std::vector<char>& include = {});

}  // namespace demix
