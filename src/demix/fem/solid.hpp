#pragma once
// Linear tetrahedra, corotational: the rotation R of the polar decomposition
// F = R U is taken out, the small-strain law acts on U - I, and the nodal
// forces come from the Biot stress R sigma. Rigid motions of any size give
// no stress. Materials: elastic or J2 elastic-plastic (FeMaterial).
#include <array>
#include <vector>

#include "demix/fem/fe_nodes.hpp"

namespace demix {

struct SolidElements {
  std::vector<std::array<int, 4>> nodes;
  std::vector<double> volume0;     ///< [m^3]
  std::vector<Mat3> inverseShape;  ///< Dm^-1, Dm = [x1 - x0, x2 - x0, x3 - x0] at t = 0
  std::vector<int> material;
  std::vector<int> part;
  std::vector<J2State> state;
  std::vector<double> plasticWork;  ///< V0 sigma : d eps_p summed over the steps [J]
  // Results of the last force computation:
  std::vector<Mat3> stress;                  ///< Cauchy (small strain): R sigma R^T [Pa]
  std::vector<std::array<Vec3, 4>> nodeForce;  ///< internal, per corner [N]

  std::size_t size() const { return nodes.size(); }
  /// Throws InputError naming `where` and the element for an inverted or flat tet.
  void add(const std::array<int, 4>& tet, const FeNodes& n, int material, int part, const std::string& where);
};

void computeSolidForces(SolidElements& e, const FeNodes& n, const std::vector<FeMaterial>& materials);

/// Stable step of one tet: its smallest height over the P-wave speed [s].
double tetCriticalStep(const std::array<Vec3, 4>& x, const FeMaterial& m);

/// Von Mises equivalent of a stress tensor [Pa].
double vonMises(const Mat3& s);

}  // namespace demix
