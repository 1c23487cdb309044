// The order of a step's force contributors: forces are summed on each DE
// in this order. A new contributor is a file in this folder and one line here.
#include "demix/model/forces/contributors.hpp"

namespace demix {

namespace {
const ForceContributor* const kTable[] = {
    &forces::kCohesiveLinks,  // Eqs. (1)-(5)
    &forces::kContacts,       // DE-DE contact after fracture
    &forces::kPlatens,        // rigid loading plates
    &forces::kFeInternal,     // FE bars, solids, rigid bodies: internal forces and gravity on the nodes
    &forces::kFeContact,      // DE-FE unilateral contact
    &forces::kBarContact,     // FE-FE: bars against solids and rigid bodies
    &forces::kBond,           // steel-concrete bond links, seed Eqs. (6)-(7)
    &forces::kGravity,        // on the DEs
    &forces::kDamping,        // last: Cundall's acts on the whole unbalanced force
};
static_assert(std::size(kTable) <= kMaxContributors, "raise kMaxContributors");
std::vector<ForceContributor> table() {
  std::vector<ForceContributor> t;
  for (const ForceContributor* c : kTable) t.push_back(*c);
  return t;
}
}  // namespace

std::span<const ForceContributor> forceContributors() {
  static const std::vector<ForceContributor> t = table();  // copied once: the entries live in other files
  return t;
}

bool hasOwnLoss(const ForceContributor& c) {
  for (const Dissipation& d : c.dissipates)
    if (d.into == Loss::Own) return true;
  return false;
}

std::vector<const ScenarioKey*> contributorKeys() {
  std::vector<const ScenarioKey*> keys;
  for (const ForceContributor& c : forceContributors())
    for (const ScenarioKey& k : c.keys) keys.push_back(&k);
  return keys;
}

}  // namespace demix
