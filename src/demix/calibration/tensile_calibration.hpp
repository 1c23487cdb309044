#pragma once
// Identification of the local tensile strength T from a target splitting
// strength (seed: "Brazilian Test Simulation", which identifies T this
// way): sigma_t = 2 P / (pi d L), P the peak of the bearing force (below)
// over the run's samples. C0 follows
// T (C0 / T kept): the cylinder splits in tension, but the DEs under the
// bearing strips crush, and with both scaled sigma_t is nearly proportional
// to T. Secant iterations on log T.
#include <functional>
#include <string>
#include <vector>

#include "demix/solver/zone_run.hpp"

namespace demix {

struct BrazilianTest {
  ZoneLoading loading;   ///< bearing strips (FE drives) or platens
  std::string press;     ///< the drive or platen whose peak force is P
  double diameter = 0;   ///< of the cylinder [m]
  double length = 0;     ///< [m]
};

struct TensileStep {
  double tensileStrength;    ///< T tried [Pa]
  double cohesion;           ///< C0 with it [Pa]
  double peakForce;          ///< P [N]
  double splittingStrength;  ///< 2 P / (pi d L) [Pa]
  double kineticToElastic;   ///< at the end of the run [-]
  long steps;
};

struct TensileCalibration {
  double tensileStrength = 0, cohesion = 0;  ///< identified [Pa]
  double splittingStrength = 0;              ///< measured with them [Pa]
  bool converged = false;
  std::vector<TensileStep> history;
};

/// The force on the bearings now: the mean of the press's and the support's
/// (the two FE drives, or the two platens, the press's kind has), or the
/// press's alone if its kind has not two. Not the press's peak over every
/// step: the pushed strip rings, and that peak catches the ringing (16 %
/// above the mean at the validation resolution). InputError if no drive or
/// platen is named `press`.
double bearingForce(const Model& solver, const std::string& press);

/// `mesh` (may be null) resolves zones given by physical group; `hooks`
/// (progress, notes) are passed to every run.
TensileCalibration calibrateTensileStrength(const Assembly& cylinder, const MicroMacroParams& elastic,
                                            const BrazilianTest& test, const DemControls& controls, double target,
                                            double tolerance, int maxIterations, const TetMesh* mesh,
                                            const std::function<void(const TensileStep&)>& onStep = {},
                                            const LoopHooks& hooks = {});

}  // namespace demix
