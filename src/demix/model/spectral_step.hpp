#pragma once
// The critical step of the DEs from their assembled stiffness: a few
// Lanczos iterations on M^-1/2 K M^-1/2 find its largest eigenvalue
// omega_max^2, and dt_crit = 2 / omega_max. A Gershgorin bound per DE
// (dem/time_step.hpp) adds up every spring at its worst and is often far
// below: its rotations bind where the assembled system's do not.
#include <cstddef>
#include <functional>
#include <vector>

#include "demix/core/vec3.hpp"

namespace demix {

/// A small motion of every DE (translations, rotations), or the force and
/// torque rows K u it calls for.
struct DeMotion {
  std::vector<Vec3> move, turn;
  explicit DeMotion(std::size_t n = 0) : move(n, Vec3::Zero()), turn(n, Vec3::Zero()) {}
  std::size_t size() const { return move.size(); }
  void setZero();
};

/// Adds K u into the rows (ku is zeroed before the first product).
using StiffnessProduct = std::function<void(const DeMotion& u, DeMotion& ku)>;

struct SpectrumEstimate {
  double omega2 = 0;   ///< largest eigenvalue of K u = omega^2 M u, on the safe side: the Ritz value plus its residual [1/s^2]
  double residual = 0; ///< the Ritz pair's residual bound, relative to omega2 [-]
  int iterations = 0;
};

/// The largest eigenvalue of K u = omega^2 M u over the DEs' six motions,
/// masses `mass` and rotary inertias `inertia` (a DE of zero mass is left
/// out). Lanczos without reorthogonalisation, from a fixed pseudo-random
/// start, until (after 20 at least) the top Ritz value's residual bound
/// falls below `tolerance` of it, or after `maxIterations`: serial, so the same on any
/// number of threads.
SpectrumEstimate largestEigenvalue(const std::vector<double>& mass, const std::vector<double>& inertia,
                                   const StiffnessProduct& stiffness, int maxIterations = 80,
                                   double tolerance = 2e-3);

}  // namespace demix
