#include "demix/dem/laws/brittle_link.hpp"

#include "demix/dem/link_laws.hpp"

namespace demix {

void updateBrittleLinks(CohesiveLinks& l, const Particles& p, double dt) {
  const auto n = std::ptrdiff_t(l.size());
  LinkFracture& f = l.fracture;
  const Vec3* x = p.position.data();
  const Vec3* v = p.velocity.data();
  const Vec3* w = p.angularVelocity.data();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    if (f.broken[k]) {  // for ever: nothing between the pair but contacts
      l.forces[k] = {0.0, Vec3::Zero(), Vec3::Zero()};
      continue;
    }
    const int i = l.ends[k][0], j = l.ends[k][1];
    const BrittleStep st = updateBrittleLink(l.state[k], l.shareI[k], f.tensileForce[k], f.cohesionForce[k], x[i], x[j],
                                             v[i], v[j], w[i], w[j], dt);
    l.forces[k] = st.forces;
    if (st.broke) {
      f.broken[k] = std::uint8_t(st.broke);
      f.fractureWork[k] = st.released;
    }
  }
}

}  // namespace demix
