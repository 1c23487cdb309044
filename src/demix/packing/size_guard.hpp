#pragma once
// How big a job will be, before it is started: tetrahedra, DEs and memory
// from the volume, the element size and the radii. A job past the memory
// limit stops with the estimate and the key to change, instead of meshing
// for an hour and dying; a structure of tens of metres is likely given in mm.
#include <cstddef>
#include <string>

namespace demix {

struct SizeEstimate {
  double tets = 0;       ///< tetrahedra of the mesh
  double particles = 0;  ///< discrete elements of the padding
  double bytes = 0;      ///< peak memory of meshing, padding and a run [B]
};

/// From the structure's volume [m^3], the element size [m] (0: already
/// meshed, then `tets` is known) and the mean DE radius [m].
SizeEstimate estimateSize(double volume, double elementSize, double meanRadius, double knownTets = 0);
/// A run of `particles` DEs already packed (an assembly file).
SizeEstimate estimateRunSize(double particles);

/// InputError if `e` needs more than `limitBytes`; the message gives the
/// estimate, `what` (what sets the size, e.g. "geometry.tets_per_edge = 1000")
/// and how to raise the limit (--max-memory).
void guardSize(const SizeEstimate& e, double limitBytes, const std::string& what);

/// A warning line (or "") when the largest extent [m] looks like millimetres.
std::string unitsWarning(double largestExtent);

}  // namespace demix
