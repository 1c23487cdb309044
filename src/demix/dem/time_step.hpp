#pragma once
// The critical time step of the explicit scheme for a linked assembly.
#include "demix/dem/cohesive_links.hpp"

namespace demix {

struct TimeStepEstimate {
  double critical;  ///< stability bound [s]
  int particle;     ///< the particle that sets it
  bool rotational;  ///< set by its rotation rather than translation
};

/// Gershgorin bound on the highest frequency of the lumped system, per
/// particle: omega^2 <= 2 sum(k) / m for translation and
/// 2 sum(k_s a^2 + ...) / I for rotation; dt_crit = 2 / omega_max. With
/// rolling resistance, every link's pair counts its rolling spring as if
/// already broken: the rubble's contacts are, to a few, the links' pairs.
TimeStepEstimate criticalTimeStep(const Particles& p, const CohesiveLinks& l);

}  // namespace demix
