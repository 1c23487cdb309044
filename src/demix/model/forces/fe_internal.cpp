// The FE parts' internal forces and gravity on their nodes (fem/fe_model.hpp).
#include "demix/fem/fe_model.hpp"
#include "demix/model/forces/contributors.hpp"

namespace demix::forces {

// Every process holds the FE parts whole and advances them alike (spread
// over processes): their energies count on the first only.
namespace {
ExactSum shared(const Stores& s, double joules) { return s.countsShared ? ExactSum(joules) : ExactSum(); }
const Dissipation kDissipates[] = {{Loss::FePlastic, [](const Stores& s) { return shared(s, s.fe->energies().plastic); }}};
}  // namespace

const ForceContributor kFeInternal{
    "fe_internal",
    [](const Stores& s) { return s.fe != nullptr; },
    [](Stores& s) { s.fe->computeForces(); },
    nullptr,  // on the FE nodes only
    [](const Stores& s) { return shared(s, s.fe->energies().strain); },
    [](const Stores& s) {
      CriticalStep c;
      c.step = s.fe->criticalTimeStep(&c.limitedBy);
      return c;
    },
    [](Stores& s, StateArchive& a) { s.fe->archive(a); },
    kDissipates,
};

}  // namespace demix::forces
