// Steel-concrete bond links (coupling/bond_links.hpp): forces on the DEs
// and on the bars' nodes.
#include <cmath>

#include "demix/coupling/bond_links.hpp"
#include "demix/fem/fe_model.hpp"
#include "demix/model/forces/contributors.hpp"

namespace demix::forces {

namespace {

// Per DE, and per bar node, the springs' sum against the mass: the
// Gershgorin bound of the bond springs alone, dt = sqrt(2 m / sum k).
CriticalStep criticalStep(const Stores& s) {
  const BondLinks& b = *s.bond;
  std::vector<double> onDe(s.particles.size(), 0.0), onNode(s.fe->nodes.size(), 0.0);
  for (std::size_t k = 0; k < b.size(); ++k) {
    const BondParams& q = b.laws[std::size_t(b.lawOfPart[b.part[k]])];
    const double perArea = q.normalStiffness + q.slipStiffness;
    onDe[b.de[k]] += perArea * b.area[k];
    for (int node : s.fe->beams.nodes[b.homeElement[k]]) onNode[node] += perArea * b.area[k];
  }
  CriticalStep c;
  for (std::size_t i = 0; i < onDe.size(); ++i)
    if (onDe[i] > 0) c.step = std::min(c.step, std::sqrt(2 * s.particles.mass[i] / onDe[i]));
  for (std::size_t i = 0; i < onNode.size(); ++i)
    if (onNode[i] > 0 && s.fe->nodes.mass[i] > 0) c.step = std::min(c.step, std::sqrt(2 * s.fe->nodes.mass[i] / onNode[i]));
  c.limitedBy = "the bond links";
  return c;
}

const Dissipation kDissipates[] = {{Loss::Bond, [](const Stores& s) -> ExactSum { return bondDissipation(*s.bond); }}};

}  // namespace

const ForceContributor kBond{
    "bond",
    [](const Stores& s) { return s.bond != nullptr; },
    [](Stores& s) { computeBondForces(*s.bond, s.particles, *s.fe); },
    [](const Stores& s, std::size_t b, std::size_t e, Vec3* F, Vec3*) {
      const BondLinks& l = *s.bond;
      for (std::size_t i = b; i < e; ++i)
        for (int j = l.deStart[i]; j < l.deStart[i + 1]; ++j) F[i] += l.forceOnDe[l.deLinks[j]];
    },
    [](const Stores& s) -> ExactSum { return bondEnergy(*s.bond); },
    criticalStep,
    [](Stores& s, StateArchive& a) { s.bond->archive(a); },
    kDissipates,
};

}  // namespace demix::forces
