#pragma once
// Damage per DE and fragments: groups of DEs still joined by intact
// cohesive links, with no intact link left between groups (seed Fig. 28).
#include <vector>

#include "demix/dem/cohesive_links.hpp"
#include "demix/dem/particles.hpp"

namespace demix {

/// Share of each DE's initial cohesive links that broke [-] (0 without links).
std::vector<double> damagePerParticle(const CohesiveLinks& links, std::size_t nParticles);

struct Fragments {
  std::vector<int> id;             ///< per DE: fragment index, 0 = the largest
  std::vector<std::size_t> size;   ///< DEs per fragment, decreasing
  std::vector<double> mass;        ///< [kg] per fragment
  std::size_t n_fragments() const { return size.size(); }
};

/// Connected components of the graph of intact links (union-find). Ties in
/// size are ordered by their smallest DE index, so ids are deterministic.
Fragments findFragments(const CohesiveLinks& links, const std::vector<double>& mass);

}  // namespace demix
