// The FE parts' internal forces and gravity on their nodes (fem/fe_model.hpp).
#include "demix/fem/fe_model.hpp"
#include "demix/model/forces/contributors.hpp"

namespace demix::forces {

namespace {
const Dissipation kDissipates[] = {{Loss::FePlastic, [](const Stores& s) -> ExactSum { return s.fe->energies().plastic; }}};
}  // namespace

const ForceContributor kFeInternal{
    "fe_internal",
    [](const Stores& s) { return s.fe != nullptr; },
    [](Stores& s) { s.fe->computeForces(); },
    nullptr,  // on the FE nodes only
    [](const Stores& s) -> ExactSum { return s.fe->energies().strain; },
    [](const Stores& s) {
      CriticalStep c;
      c.step = s.fe->criticalTimeStep(&c.limitedBy);
      return c;
    },
    [](Stores& s, StateArchive& a) { s.fe->archive(a); },
    kDissipates,
};

}  // namespace demix::forces
