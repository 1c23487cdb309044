// Contact between the FE parts: the bars against the surfaces of solids and
// rigid bodies (fem/bar_contact.hpp). Forces on FE nodes only.
#include "demix/fem/bar_contact.hpp"
#include "demix/model/forces/contributors.hpp"

namespace demix::forces {

// Every process holds the FE parts whole and computes this alike (spread
// over processes): its energies count on the first only.
namespace {
ExactSum shared(const Stores& s, double joules) { return s.countsShared ? ExactSum(joules) : ExactSum(); }
const Dissipation kDissipates[] = {{Loss::FeFriction, [](const Stores& s) { return shared(s, s.barContact->frictionEnergy()); }}};
}  // namespace

const ForceContributor kBarContact{
    "bar_contact",
    [](const Stores& s) { return s.barContact != nullptr; },
    [](Stores& s) { s.barContact->compute(*s.fe, s.clock.timeStep); },
    nullptr,  // on the FE nodes only
    [](const Stores& s) { return shared(s, s.barContact->energy()); },
    nullptr,  // the penalty is capped against the step itself
    [](Stores& s, StateArchive& a) { s.barContact->archive(a); },
    kDissipates,
};

}  // namespace demix::forces
