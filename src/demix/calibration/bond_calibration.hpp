#pragma once
// Identification of the bond links on a simulated pull-out test (seed:
// "the interaction distance D_int is calibrated by simulated pull-out
// tests", after Torre-Casanova 2012): lambda_a, and the slip stiffness if
// asked, chosen among candidates so that the mean bond stress F / (pi phi
// l_b) against the free-end slip follows the bond-slip law the links were
// given. The links' law is the local one; what the test measures is the
// member's, through the concrete around the bar, which is what lambda_a
// (how much concrete the bar holds on to) tunes.
#include <functional>
#include <string>
#include <vector>

#include "demix/coupling/bond_law.hpp"
#include "demix/solver/zone_run.hpp"

namespace demix {

struct PullOutTest {
  ZoneLoading loading;       ///< the pull-out, with the bar's bond law in loading.fem.bonds
  std::string pull;          ///< the FE drive that pulls the bar
  std::string freeEnd;       ///< the FE probe at the bar's free end
  double diameter = 0;       ///< of the bar [m]
  double bondedLength = 0;   ///< l_b [m]
};

/// Mean bond stress against free-end slip, in the order sampled [m, Pa].
struct BondSlipCurve {
  std::vector<double> slip, stress;
  double peakStress() const;
  double slipAtPeak() const;
};

/// RMS of (tau_test(s) - tau(s)) / tau_max over 200 slips evenly spread on
/// (0, s3], tau_test interpolated on the curve's points of growing slip
/// (a point whose slip is no larger than an earlier one's is skipped).
/// InputError if the curve does not reach s3.
double curveError(const BondSlipCurve& curve, const BondSlipEnvelope& law);

struct PullOutStep {
  double interactionFactor = 0, slipStiffness = 0;
  double peakStress = 0, slipAtPeak = 0;  ///< [Pa, m]
  double error = 0;                       ///< curveError [-]
  int bondLinks = 0;
  long steps = 0;
  BondSlipCurve curve;
};

struct BondCalibration {
  double interactionFactor = 0, slipStiffness = 0;  ///< the best candidates
  double error = 0;
  std::vector<PullOutStep> history;
};

/// The bond law the pulled bar follows (index into loading.fem.bonds).
/// InputError if no drive is named test.pull or no law bonds its bar.
std::size_t pulledBarLaw(const PullOutTest& test);

/// Every pair of candidates, one pull-out each; the one of least curve
/// error wins (the first of equals). `mesh` (may be null) resolves zones
/// given by physical group; `hooks` (progress, notes) go to every run.
BondCalibration calibrateBond(const Assembly& sample, const MicroMacroParams& material, const PullOutTest& test,
                              const DemControls& controls, const std::vector<double>& interactionFactors,
                              const std::vector<double>& slipStiffnesses, const TetMesh* mesh,
                              const std::function<void(const PullOutStep&)>& onStep = {}, const LoopHooks& hooks = {});

}  // namespace demix
