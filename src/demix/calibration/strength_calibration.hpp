#pragma once
// Identification of the cohesion C0 from a target compressive strength
// (the seed's order: alpha, beta, gamma first, then C0 and xi in
// compression, then T in the Brazilian test). xi is kept as given: the
// peak stress depends little on it, and the seed uses xi = 5 throughout.
#include <functional>
#include <vector>

#include "demix/solver/lab_test.hpp"

namespace demix {

struct StrengthStep {
  double cohesion;      ///< C0 tried [Pa]
  double peakStress;    ///< |peak| of the compression test [Pa]
  long steps;
};

struct StrengthCalibration {
  double cohesion = 0;            ///< identified C0 [Pa]
  double compressiveStrength = 0; ///< measured with it [Pa]
  bool converged = false;
  bool saturated = false;  ///< sigma_c no longer grows with C0 (T governs)
  std::vector<StrengthStep> history;
};

/// Secant iterations on log C0 until |sigma_c - target| <= tolerance target.
/// `test` must be a compression test driven past the peak.
StrengthCalibration calibrateCohesion(const Assembly& sample, const MicroMacroParams& elastic,
                                      const LabTestSpec& test, const DemControls& controls, double target,
                                      double tolerance, int maxIterations,
                                      const std::function<void(const StrengthStep&)>& onStep = {});

}  // namespace demix
