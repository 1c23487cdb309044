#include "demix/calibration/tensile_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "demix/calibration/log_secant.hpp"
#include "demix/core/error.hpp"

namespace demix {

double pressPeakForce(const ZoneRunResult& r, const std::string& press) {
  for (const auto& d : r.drives)
    if (d.name == press) return d.peakForce;
  for (const auto& w : r.platens)
    if (w.name == press) return w.peakNormalForce;
  throw InputError("calibration.press: no FE drive or platen is named '" + press + "'");
}

TensileCalibration calibrateTensileStrength(const Assembly& cylinder, const MicroMacroParams& elastic,
                                            const BrazilianTest& test, const DemControls& controls, double target,
                                            double tolerance, int maxIterations, const TetMesh* mesh,
                                            const std::function<void(const TensileStep&)>& onStep,
                                            const LoopHooks& hooks) {
  if (!controls.fracture) throw InputError("the tensile calibration needs the concrete law: material.tensile_strength ...");
  if (!(target > 0)) throw InputError("calibration.tensile_strength must be positive");
  if (!(test.diameter > 0 && test.length > 0)) throw InputError("the Brazilian test needs a cylinder (geometry.shape)");
  // Fail before the first run, not after it, on a wrong press name.
  const auto named = [&](const auto& part) { return part.name == test.press; };
  if (std::none_of(test.loading.fem.drives.begin(), test.loading.fem.drives.end(), named) &&
      std::none_of(test.loading.platens.begin(), test.loading.platens.end(), named))
    throw InputError("calibration.press: no FE drive or platen is named '" + test.press + "'");

  TensileCalibration out;
  const double ratio = controls.fracture->cohesion / controls.fracture->tensileStrength;
  auto run = [&](double t) {
    DemControls c = controls;
    c.fracture->tensileStrength = t;
    c.fracture->cohesion = ratio * t;
    const ZoneRunResult r = runZones(cylinder, elastic, test.loading, c, mesh, hooks);
    const double p = pressPeakForce(r, test.press);
    TensileStep st{t, ratio * t, p, 2 * p / (std::numbers::pi * test.diameter * test.length),
                   r.energies.kinetic / std::max(r.energies.elastic, 1e-30), r.steps};
    out.history.push_back(st);
    if (onStep) onStep(st);
    return st.splittingStrength;
  };
  LogSecant secant(std::log(controls.fracture->tensileStrength), std::log(target));
  for (int it = 0; it < maxIterations; ++it) {
    const double t = std::exp(secant.x());
    const double f = run(t);
    out.tensileStrength = t;
    out.cohesion = ratio * t;
    out.splittingStrength = f;
    if (std::abs(f - target) <= tolerance * target) {
      out.converged = true;
      break;
    }
    secant.step(std::log(f));
  }
  return out;
}

}  // namespace demix
