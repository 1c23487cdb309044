#pragma once
// The RC beam of the seed's impact test (1.3 x 0.15 x 0.2 m) padded at its
// mesh 1 (Rmax 10.5 / Rmin 3.5 mm, ~21k DEs), once per benchmark program.
#include "demix/mesh/gmsh_mesher.hpp"
#include "demix/packing/sphere_padder.hpp"

namespace bench {

inline const demix::Assembly& beamMesh1() {
  static const demix::Assembly a = [] {
    demix::ShapeSpec s;
    s.size = {1.3, 0.15, 0.2};
    demix::PaddingParams p;
    p.rmax = 10.5e-3;
    p.rmin = 3.5e-3;
    return demix::padMesh(demix::meshShape(s, 4.0 * (p.rmin + p.rmax)), p);
  }();
  return a;
}

}  // namespace bench
