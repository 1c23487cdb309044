// Gravity on the DEs: m g on each, constant.
#include "demix/model/forces/contributors.hpp"

namespace demix::forces {

const ForceContributor kGravity{
    "gravity",
    [](const Stores& s) { return s.gravity.squaredNorm() > 0; },
    [](Stores&) {},
    [](const Stores& s, std::size_t b, std::size_t e, Vec3* F, Vec3*) {
      const Vec3 g = s.gravity;
      for (std::size_t i = b; i < e; ++i) F[i] += s.particles.mass[i] * g;
    },
    nullptr,  // its work is counted from the DEs' positions (Model::energies)
    nullptr,
    nullptr,
};

}  // namespace demix::forces
