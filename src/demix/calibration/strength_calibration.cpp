#include "demix/calibration/strength_calibration.hpp"

#include <algorithm>
#include <cmath>

#include "demix/core/error.hpp"

namespace demix {

StrengthCalibration calibrateCohesion(const Assembly& sample, const MicroMacroParams& elastic, const LabTestSpec& test,
                                      const DemControls& controls, double target, double tolerance, int maxIterations,
                                      const std::function<void(const StrengthStep&)>& onStep) {
  if (!controls.fracture) throw InputError("the strength calibration needs the concrete law: material.tensile_strength ...");
  if (!(target > 0)) throw InputError("calibration.compressive_strength must be positive");
  StrengthCalibration out;
  auto run = [&](double c0) {
    DemControls c = controls;
    c.fracture->cohesion = c0;
    LabTestResult r = runLabTest(sample, elastic, test, c);
    StrengthStep st{c0, std::abs(r.peakStress), r.steps};
    out.history.push_back(st);
    if (onStep) onStep(st);
    return st.peakStress;
  };
  double x = std::log(std::max(controls.fracture->cohesion, 1e3)), px = 0, pf = 0;
  for (int it = 0; it < maxIterations; ++it) {
    const double f = run(std::exp(x));
    if (std::abs(f - target) <= tolerance * target) {
      out.converged = true;
      out.cohesion = std::exp(x);
      out.compressiveStrength = f;
      return out;
    }
    double next;
    const double lf = std::log(f), lt = std::log(target);
    // sigma_c stopped following C0: tensile splitting governs the failure.
    if (it > 0 && f < target && x > px && std::abs(lf - pf) < 0.005) {
      out.cohesion = std::exp(x);
      out.compressiveStrength = f;
      out.saturated = true;
      return out;
    }
    if (it == 0 || lf == pf) {
      next = x + (lt - lf);  // as if sigma_c were proportional to C0
    } else {
      const double slope = (lf - pf) / (x - px);
      next = slope > 0.05 ? x + (lt - lf) / slope : x + (lt - lf);
    }
    px = x;
    pf = lf;
    x = std::clamp(next, x - 1.5, x + 1.5);
  }
  out.cohesion = out.history.back().cohesion;
  out.compressiveStrength = out.history.back().peakStress;
  return out;
}

}  // namespace demix
