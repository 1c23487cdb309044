// Steel-concrete bond links (coupling/bond_links.hpp): forces on the DEs
// and on the bars' nodes.
#include <cmath>

#include "demix/coupling/bond_links.hpp"
#include "demix/fem/fe_model.hpp"
#include "demix/model/forces/contributors.hpp"
#include "demix/parallel/communicator.hpp"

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

const Dissipation kDissipates[] = {
    {Loss::Bond, [](const Stores& s) -> ExactSum { return bondDissipation(*s.bond, s.owned); }}};

// Spread over processes, a link is computed where its DE is owned; the
// bars' nodes, held whole by every process, take every link's share in
// link order, as on one process. Each link's share and the element it acts
// on (P_N slides) go to every process.
struct NodeShare {
  double link, element;
  double force[6];
};
struct Shares {
  std::vector<NodeShare> mine, all;
};

void shareNodeForces(Stores& s) {
  BondLinks& b = *s.bond;
  Shares* sh = ownState<Shares>(s, "bond");
  if (!sh) sh = &makeOwnState<Shares>(s, "bond");
  sh->mine.clear();
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (!s.owned[b.de[k]]) continue;
    NodeShare& r = sh->mine.emplace_back();
    r.link = double(k);
    r.element = b.element[k];
    for (int a = 0; a < 3; ++a) r.force[a] = b.nodeForce[k][0][a], r.force[3 + a] = b.nodeForce[k][1][a];
  }
  s.comm->allGatherRecords(sh->mine, sh->all);
  for (const NodeShare& r : sh->all) {
    const auto k = std::size_t(r.link);
    b.element[k] = int(r.element);
    b.nodeForce[k] = {Vec3(r.force[0], r.force[1], r.force[2]), Vec3(r.force[3], r.force[4], r.force[5])};
  }
}

void compute(Stores& s) {
  computeBondLinkForces(*s.bond, s.particles, *s.fe, s.owned);
  if (s.comm) shareNodeForces(s);
  addBondNodeForces(*s.bond, *s.fe);
}

}  // namespace

const ForceContributor kBond{
    "bond",
    [](const Stores& s) { return s.bond != nullptr; },
    compute,
    [](const Stores& s, std::size_t b, std::size_t e, Vec3* F, Vec3*) {
      const BondLinks& l = *s.bond;
      for (std::size_t i = b; i < e; ++i)
        for (int j = l.deStart[i]; j < l.deStart[i + 1]; ++j) F[i] += l.forceOnDe[l.deLinks[j]];
    },
    [](const Stores& s) -> ExactSum { return bondEnergy(*s.bond, s.owned); },
    criticalStep,
    [](Stores& s, StateArchive& a) { s.bond->archive(a); },
    kDissipates,
};

}  // namespace demix::forces
