#pragma once
// Packing quality (seed Figs. 2-4): size distribution, compactness,
// coordination, and isotropy of link orientations per coordinate plane.
#include <array>
#include <string>
#include <vector>

#include "demix/mesh/tet_mesh.hpp"
#include "demix/packing/assembly.hpp"

namespace demix {

/// Orientation statistics of links projected on one plane.
struct Rosette {
  std::string plane;            ///< "XY", "YZ" or "XZ"
  std::vector<double> binCount; ///< links per angular bin over [0, 180) deg
  std::size_t projected = 0;    ///< links with a non-zero projection
  /// (l1 - l2) / (l1 + l2) of the 2D fabric tensor of projected unit vectors:
  /// 0 for a uniform distribution, 1 when all links are parallel [-].
  double anisotropy = 0;
  /// Standard deviation / mean of the bin counts [-].
  double binVariation = 0;
};

struct PackingMetrics {
  std::size_t count = 0;
  double rmin = 0, rmax = 0, rmean = 0;  ///< of the spheres [m]
  std::vector<double> histogramEdges;    ///< radius bin edges [m]
  std::vector<std::size_t> histogram;    ///< spheres per radius bin
  double domainVolume = 0;               ///< [m^3]
  double sphereVolume = 0;               ///< [m^3]
  double solidFraction = 0;              ///< sphere volume / domain volume [-]
  double probeSolidFraction = -1;        ///< inside a spherical probe away from walls; -1 if no room [-]
  double probeRadius = 0;                ///< [m]
  double interactionRange = 1;           ///< factor on R_I + R_J [-]
  std::size_t links = 0;                 ///< pairs within the interaction range
  double coordination = 0;               ///< 2 links / count [-]
  double contactCoordination = 0;        ///< same for touching pairs (factor 1 + 1e-3) [-]
  double maxOverlap = 0;                 ///< max (R_I + R_J - d) / (R_I + R_J) [-]
  std::array<double, 3> fabricEigen{};   ///< eigenvalues of the 3D fabric tensor, ascending [-]
  std::array<Rosette, 3> rosettes;       ///< XY, YZ, XZ
};

struct MetricsOptions {
  double interactionRange = 1.2;
  int radiusBins = 20;
  int angleBins = 18;  ///< 10 degree sectors
};

/// `mesh` gives the domain volume and the probe placement; may be null.
PackingMetrics computeMetrics(const Assembly& a, const TetMesh* mesh, const MetricsOptions& options);

/// Rosette and fabric of a set of unit link directions (exposed for tests).
Rosette rosetteOf(const std::vector<Vec3>& directions, int plane, int bins);

}  // namespace demix
