#include "demix/calibration/tensile_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "demix/calibration/log_secant.hpp"
#include "demix/core/error.hpp"
#include "demix/fem/fe_model.hpp"

namespace demix {

double bearingForce(const Model& solver, const std::string& press) {
  // The press's kind (FE drives or platens): the mean over the two bearings,
  // or the press alone if there are more or fewer of its kind.
  std::vector<double> forces;
  double own = -1;
  if (const FeModel* fe = solver.fem())
    for (const NodeDrive& d : fe->drives) {
      forces.push_back(d.reaction.norm());
      if (d.name == press) own = forces.back();
    }
  if (own < 0) {
    forces.clear();
    for (const Platen& w : solver.platens()) {
      forces.push_back(w.reaction.norm());
      if (w.name == press) own = forces.back();
    }
  }
  if (own < 0) throw InputError("calibration.press: no FE drive or platen is named '" + press + "'");
  return forces.size() == 2 ? 0.5 * (forces[0] + forces[1]) : own;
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
  double peak = 0;
  LoopHooks sampled = hooks;
  sampled.sample = [&](const Model& solver, const Energies& e) {
    peak = std::max(peak, bearingForce(solver, test.press));
    if (hooks.sample) hooks.sample(solver, e);
  };
  const double ratio = controls.fracture->cohesion / controls.fracture->tensileStrength;
  auto run = [&](double t) {
    DemControls c = controls;
    c.fracture->tensileStrength = t;
    c.fracture->cohesion = ratio * t;
    peak = 0;
    const ZoneRunResult r = runZones(cylinder, elastic, test.loading, c, mesh, sampled);
    const double p = peak;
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
