#pragma once
// Identification of the packing parameters alpha, beta, gamma of Eq. (1)
// from target E and nu, by virtual uniaxial tests (docs/calibration.md).
//
// Why two unknowns are enough: Eq. (1) gives K_S / K_N = (1 - alpha nu) /
// (1 + nu) =: rho, which alone sets the sample's Poisson ratio, and
// K_N = (E S_int / D) s with s = (1 + alpha) / (beta (1 + nu) + gamma (1 -
// alpha nu)), which scales its Young modulus linearly. We solve nu(rho) =
// nu_target by secant iterations on log rho, rescale s after every test by
// E_target / E_measured, and report beta = gamma (the one free choice).
#include <functional>
#include <vector>

#include "demix/solver/lab_test.hpp"

namespace demix {

struct ElasticTargets {
  double youngModulus = 30e9;  ///< [Pa]
  double poissonRatio = 0.2;   ///< [-], not 0
  double tolerance = 0.005;    ///< relative, on E and nu [-]
  int maxIterations = 12;
};

struct CalibrationStep {
  double shearRatio;         ///< rho = K_S / K_N [-]
  double scale;              ///< s [-]
  MicroMacroParams params;   ///< alpha, beta, gamma used
  LabTestResult test;
};

struct ElasticCalibration {
  MicroMacroParams params;    ///< identified
  double youngModulus = 0;    ///< measured with them [Pa]
  double poissonRatio = 0;    ///< measured with them [-]
  bool converged = false;
  std::vector<CalibrationStep> history;
};

/// The parameters for given rho and s (beta = gamma).
MicroMacroParams paramsFromRatios(double youngModulus, double poissonRatio, double shearRatio, double scale);

ElasticCalibration calibrateElastic(const Assembly& sample, const ElasticTargets& targets, const LabTestSpec& test,
                                    const DemControls& controls,
                                    const std::function<void(const CalibrationStep&)>& onStep = {});

}  // namespace demix
