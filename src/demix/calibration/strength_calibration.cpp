#include "demix/calibration/strength_calibration.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>

#include "demix/calibration/log_secant.hpp"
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
  LogSecant secant(std::log(std::max(controls.fracture->cohesion, 1e3)), std::log(target));
  for (int it = 0; it < maxIterations; ++it) {
    const double x = secant.x();
    const double f = run(std::exp(x));
    out.cohesion = std::exp(x);
    out.compressiveStrength = f;
    if (std::abs(f - target) <= tolerance * target) {
      out.converged = true;
      return out;
    }
    // sigma_c stopped following C0: tensile splitting governs the failure.
    if (it > 0 && f < target && x > secant.previousX() && std::abs(std::log(f) - secant.previousLogF()) < 0.005) {
      out.saturated = true;
      return out;
    }
    secant.step(std::log(f));
  }
  return out;
}

double fractureEnergy(const LabTestResult& r) {
  // Separated: the load is gone (5 % of the peak). Not "two fragments": DEs
  // on the rough crack faces can stay linked to both sides, their links
  // turning like pin joints as the crack opens, so the link graph may stay
  // connected while the sample carries nothing.
  if (std::abs(r.stress) > 0.05 * std::abs(r.peakStress))
    throw InputError(fmt::format("the tension test did not separate the sample (stress at the end {:.0f} % of the "
                                 "peak): raise calibration.fracture_strain",
                                 100 * std::abs(r.stress) / std::max(std::abs(r.peakStress), 1e-30)));
  return r.dissipated / r.area;
}

SofteningCalibration calibrateSoftening(const Assembly& sample, const MicroMacroParams& elastic,
                                        const LabTestSpec& test, const DemControls& controls, double target,
                                        double tolerance, int maxIterations,
                                        const std::function<void(const SofteningStep&)>& onStep) {
  if (!controls.fracture) throw InputError("the softening calibration needs the concrete law: material.tensile_strength ...");
  if (!(target > 0)) throw InputError("calibration.fracture_energy must be positive");
  if (!(test.strain > 0)) throw InputError("the fracture energy is measured in tension: the test's strain must be positive");
  SofteningCalibration out;
  auto run = [&](double xi) {
    DemControls c = controls;
    c.fracture->softening = xi;
    LabTestResult r = runLabTest(sample, elastic, test, c);
    SofteningStep st{xi, fractureEnergy(r), r.steps};
    out.history.push_back(st);
    if (onStep) onStep(st);
    return st.fractureEnergy;
  };
  const double lowest = std::log1p(kSmallestSoftening);
  LogSecant secant(std::log1p(std::max(controls.fracture->softening, kSmallestSoftening)), std::log(target), 0.1);
  for (int it = 0; it < maxIterations; ++it) {
    const double x = secant.x();
    const double g = run(std::expm1(x));
    out.softening = std::expm1(x);
    out.fractureEnergy = g;
    if (std::abs(g - target) <= tolerance * target) {
      out.converged = true;
      return out;
    }
    if (x <= lowest && g > target) {
      out.outOfReach = true;
      return out;
    }
    secant.step(std::log(g));
    secant.floor(lowest);
  }
  return out;
}

}  // namespace demix
