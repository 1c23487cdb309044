#pragma once
// How many DEs thick a meshed volume is where it is thinnest. Parameters
// identified on one sample transfer to a member only when it is many DEs
// thick: on thin parts the packing's wall layer, with fewer links, weighs
// more and the member comes out too soft (docs/validation.md, "Resolution
// of a member"). `pack`, `run` and `calibrate` report the figure and warn
// below what that study showed converged.
#include <string>
#include <vector>

#include "demix/mesh/tet_mesh.hpp"

namespace demix {

struct VolumeThickness {
  int group = 0;         ///< physical volume tag (0: none)
  std::string name;      ///< the group's name, "" if none
  double thickness = 0;  ///< of its thinnest part [m]
};

/// Per physical volume, the thickness of its thinnest part: from each
/// boundary face of the volume (a fixed sample of at most `maxFaces`), the
/// distance along its inward normal to where the ray leaves the volume; the
/// least of them. A box gives its smallest side, a cylinder the smaller of
/// its diameter and length, a beam its width.
std::vector<VolumeThickness> thinnestParts(const TetMesh& mesh, std::size_t maxFaces = 4000);

/// Below this many Rmax across its thinnest part, a member's stiffness
/// depends on its thickness by more than 5 % (docs/validation.md).
inline constexpr double kConvergedRmaxAcross = 19;

/// A warning line for each volume thinner than kConvergedRmaxAcross x rmax
/// ("" if none), naming the volume, its thickness in m and in Rmax.
std::string resolutionWarning(const std::vector<VolumeThickness>& parts, double rmax);

}  // namespace demix
