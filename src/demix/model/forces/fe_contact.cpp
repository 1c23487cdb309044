// Unilateral frictional contact between the DEs and the FE parts
// (coupling/fe_contact.hpp): forces on both sides.
#include <algorithm>
#include <numeric>

#include "demix/coupling/fe_contact.hpp"
#include "demix/model/forces/contributors.hpp"
#include "demix/parallel/communicator.hpp"

namespace demix::forces {

namespace {

const Dissipation kDissipates[] = {{Loss::FeFriction, [](const Stores& s) -> ExactSum { return s.feContact->frictionSum(); }}};

// Spread over processes, a DE's contacts are computed where it is owned;
// the FE nodes, held whole by every process, take every contact's share in
// the one process's order: by DE, each DE's all from its owner.
struct Shares {
  std::vector<FeNodeShare> mine, all, merged;
  std::vector<std::size_t> order;
};

void compute(Stores& s) {
  FeContact& c = *s.feContact;
  c.update(s.particles, *s.fe, false, s.owned, s.comm);
  c.computeContacts(s.particles, *s.fe, s.clock.timeStep);
  if (!s.comm) {
    c.addToNodes(*s.fe);
    return;
  }
  Shares* sh = ownState<Shares>(s, "fe_contact");
  if (!sh) sh = &makeOwnState<Shares>(s, "fe_contact");
  c.sharesOfActive(sh->mine);
  s.comm->allGatherRecords(sh->mine, sh->all);
  sh->order.resize(sh->all.size());
  std::iota(sh->order.begin(), sh->order.end(), std::size_t(0));
  std::sort(sh->order.begin(), sh->order.end(), [&](std::size_t a, std::size_t b) {
    return sh->all[a].de != sh->all[b].de ? sh->all[a].de < sh->all[b].de : a < b;
  });
  sh->merged.resize(sh->all.size());
  for (std::size_t k = 0; k < sh->order.size(); ++k) sh->merged[k] = sh->all[sh->order[k]];
  c.addShares(sh->merged, *s.fe);
}

}  // namespace

const ForceContributor kFeContact{
    "fe_contact",
    [](const Stores& s) { return s.feContact != nullptr; },
    compute,
    [](const Stores& s, std::size_t b, std::size_t e, Vec3* F, Vec3* T) {
      for (std::size_t i = b; i < e; ++i) s.feContact->addTo(int(i), F[i], T[i]);
    },
    [](const Stores& s) -> ExactSum { return s.feContact->energySum(); },
    nullptr,  // the penalty is capped against the step itself (coupling/fe_contact.hpp)
    [](Stores& s, StateArchive& a) { s.feContact->archive(a); },
    kDissipates,
};

}  // namespace demix::forces
