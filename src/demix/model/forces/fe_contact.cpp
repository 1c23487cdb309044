// Unilateral frictional contact between the DEs and the FE parts
// (coupling/fe_contact.hpp): forces on both sides.
#include "demix/coupling/fe_contact.hpp"
#include "demix/model/forces/contributors.hpp"

namespace demix::forces {

namespace {
const Dissipation kDissipates[] = {{Loss::FeFriction, [](const Stores& s) -> ExactSum { return s.feContact->frictionEnergy(); }}};
}  // namespace

const ForceContributor kFeContact{
    "fe_contact",
    [](const Stores& s) { return s.feContact != nullptr; },
    [](Stores& s) {
      s.feContact->update(s.particles, *s.fe);
      s.feContact->compute(s.particles, *s.fe, s.clock.timeStep);
    },
    [](const Stores& s, std::size_t b, std::size_t e, Vec3* F, Vec3* T) {
      for (std::size_t i = b; i < e; ++i) s.feContact->addTo(int(i), F[i], T[i]);
    },
    [](const Stores& s) -> ExactSum { return s.feContact->energy(); },
    nullptr,  // the penalty is capped against the step itself (coupling/fe_contact.hpp)
    [](Stores& s, StateArchive& a) { s.feContact->archive(a); },
    kDissipates,
};

}  // namespace demix::forces
