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

DirectTensionCalibration calibrateDirectTension(const Assembly& sample, const MicroMacroParams& elastic,
                                                const LabTestSpec& test, const DemControls& controls, double target,
                                                double tolerance, int maxIterations,
                                                const std::function<void(const DirectTensionStep&)>& onStep) {
  if (!controls.fracture) throw InputError("the direct tension stage needs the concrete law: material.tensile_strength ...");
  if (!(target > 0)) throw InputError("calibration.direct_tensile_strength must be positive");
  if (!(test.strain > 0)) throw InputError("the direct tensile strength is measured in tension: the test's strain must be positive");
  DirectTensionCalibration out;
  LogSecant secant(std::log(controls.fracture->tensileStrength), std::log(target));
  for (int it = 0; it < maxIterations; ++it) {
    DemControls c = controls;
    c.fracture->tensileStrength = std::exp(secant.x());
    const LabTestResult r = runLabTest(sample, elastic, test, c);
    const DirectTensionStep st{c.fracture->tensileStrength, std::abs(r.peakStress), r.steps};
    out.history.push_back(st);
    if (onStep) onStep(st);
    out.tensileStrength = st.tensileStrength;
    out.directTensileStrength = st.peakStress;
    if (std::abs(st.peakStress - target) <= tolerance * target) {
      out.converged = true;
      return out;
    }
    secant.step(std::log(st.peakStress));
  }
  return out;
}

double fractureEnergy(const LabTestResult& r) {
  // Separated: the load is gone (5 % of the peak, on average over the end of
  // the run: the halves ring freely once apart). Not "two fragments": DEs
  // on the rough crack faces can stay linked to both sides, their links
  // turning like pin joints as the crack opens, so the link graph may stay
  // connected while the sample carries nothing.
  if (std::abs(r.meanStressAtEnd) > 0.05 * std::abs(r.peakStress))
    throw InputError(fmt::format("the tension test did not separate the sample (mean stress over the end of the run "
                                 "{:.0f} % of the peak): raise calibration.fracture_strain",
                                 100 * std::abs(r.meanStressAtEnd) / std::max(std::abs(r.peakStress), 1e-30)));
  return r.dissipated / r.area;
}

namespace {

// Secant iterations on log(1 + xi) -- G_f of a link that breaks is
// proportional to 1 + xi -- until |G_f - target| <= tolerance target;
// `measure(xi)` runs one test to separation and returns its G_f.
SofteningCalibration identifySoftening(const DemControls& controls, double target, double tolerance, int maxIterations,
                                       const std::function<SofteningStep(const DemControls&)>& measure,
                                       const std::function<void(const SofteningStep&)>& onStep) {
  if (!controls.fracture) throw InputError("the softening calibration needs the concrete law: material.tensile_strength ...");
  if (!(target > 0)) throw InputError("calibration.fracture_energy must be positive");
  SofteningCalibration out;
  const double lowest = std::log1p(kSmallestSoftening);
  LogSecant secant(std::log1p(std::max(controls.fracture->softening, kSmallestSoftening)), std::log(target), 0.1);
  for (int it = 0; it < maxIterations; ++it) {
    const double x = secant.x();
    DemControls c = controls;
    c.fracture->softening = std::expm1(x);
    const SofteningStep st = measure(c);
    out.history.push_back(st);
    if (onStep) onStep(st);
    out.softening = st.softening;
    out.fractureEnergy = st.fractureEnergy;
    if (std::abs(st.fractureEnergy - target) <= tolerance * target) {
      out.converged = true;
      return out;
    }
    if (x <= lowest && st.fractureEnergy > target) {
      out.outOfReach = true;
      return out;
    }
    secant.step(std::log(st.fractureEnergy));
    secant.floor(lowest);
  }
  return out;
}

}  // namespace

SofteningCalibration calibrateSoftening(const Assembly& sample, const MicroMacroParams& elastic,
                                        const LabTestSpec& test, const DemControls& controls, double target,
                                        double tolerance, int maxIterations,
                                        const std::function<void(const SofteningStep&)>& onStep) {
  if (!(test.strain > 0)) throw InputError("the fracture energy is measured in tension: the test's strain must be positive");
  auto measure = [&](const DemControls& c) {
    LabTestResult r = runLabTest(sample, elastic, test, c);
    return SofteningStep{c.fracture->softening, fractureEnergy(r), r.steps};
  };
  return identifySoftening(controls, target, tolerance, maxIterations, measure, onStep);
}

TensionSofteningCalibration calibrateTensionAndSoftening(const Assembly& sample, const MicroMacroParams& elastic,
                                                         const LabTestSpec& test, const DemControls& controls,
                                                         double tensileTarget, double tensileTolerance,
                                                         double energyTarget, double energyTolerance, int maxIterations,
                                                         const std::function<void(const TensionSofteningStep&)>& onStep) {
  if (!controls.fracture) throw InputError("the tension stages need the concrete law: material.tensile_strength ...");
  if (!(tensileTarget > 0)) throw InputError("calibration.direct_tensile_strength must be positive");
  if (!(energyTarget > 0)) throw InputError("calibration.fracture_energy must be positive");
  if (!(test.strain > 0)) throw InputError("the fracture energy is measured in tension: the test's strain must be positive");
  TensionSofteningCalibration out;
  const double lowest = std::log1p(kSmallestSoftening);
  const double targetRatio = energyTarget / (tensileTarget * tensileTarget);
  LogSecant secant(std::log1p(std::max(controls.fracture->softening, kSmallestSoftening)), std::log(targetRatio), 0.1);
  double t = controls.fracture->tensileStrength;
  for (int it = 0; it < maxIterations; ++it) {
    DemControls c = controls;
    c.fracture->tensileStrength = t;
    c.fracture->softening = std::expm1(secant.x());
    const LabTestResult r = runLabTest(sample, elastic, test, c);
    const TensionSofteningStep st{t, c.fracture->softening, std::abs(r.peakStress), fractureEnergy(r), r.steps};
    out.history.push_back(st);
    if (onStep) onStep(st);
    out.tensileStrength = st.tensileStrength;
    out.softening = st.softening;
    out.directTensileStrength = st.peakStress;
    out.fractureEnergy = st.fractureEnergy;
    const double ratio = st.fractureEnergy / (st.peakStress * st.peakStress);
    if (std::abs(st.peakStress - tensileTarget) <= tensileTolerance * tensileTarget &&
        std::abs(st.fractureEnergy - energyTarget) <= energyTolerance * energyTarget) {
      out.converged = true;
      return out;
    }
    if (secant.x() <= lowest && ratio > targetRatio) {
      out.outOfReach = true;
      return out;
    }
    t *= tensileTarget / st.peakStress;
    secant.step(std::log(ratio));
    secant.floor(lowest);
  }
  return out;
}

double fractureEnergy(const ZoneRunResult& r, const std::string& pull, double crackArea) {
  const auto z = std::find(r.zoneNames.begin(), r.zoneNames.end(), pull);
  if (z == r.zoneNames.end()) throw InputError("calibration.pull: no [[loading.zone]] is named '" + pull + "'");
  const std::size_t k = std::size_t(z - r.zoneNames.begin());
  // As in the lab test: the load gone on average over the end (the pieces
  // ring), whatever the link graph, which pin-jointed DEs may keep connected.
  const double end = k < r.meanReactionsAtEnd.size() ? r.meanReactionsAtEnd[k] : r.reactions[k].norm();
  const double peak = r.peakReactions[k];
  if (end > 0.05 * peak)
    throw InputError(fmt::format("the notched sample did not come apart (force of zone '{}' over the end {:.0f} N, "
                                 "{:.0f} % of its peak {:.0f} N): pull it further (its displacement, or "
                                 "loading.duration)",
                                 pull, end, 100 * end / std::max(peak, 1e-30), peak));
  return (r.energies.work - r.energies.elastic - r.energies.kinetic) / crackArea;
}

SofteningCalibration calibrateSoftening(const Assembly& sample, const MicroMacroParams& elastic,
                                        const NotchedTension& test, const DemControls& controls, double target,
                                        double tolerance, int maxIterations, const TetMesh* mesh,
                                        const std::function<void(const SofteningStep&)>& onStep,
                                        const LoopHooks& hooks) {
  if (!(test.crackArea > 0)) throw InputError("calibration.crack_area must be positive");
  if (std::none_of(test.loading.zones.begin(), test.loading.zones.end(),
                   [&](const ZoneSpec& z) { return z.name == test.pull; }))
    throw InputError("calibration.pull: no [[loading.zone]] is named '" + test.pull + "'");
  auto measure = [&](const DemControls& c) {
    const ZoneRunResult r = runZones(sample, elastic, test.loading, c, mesh, hooks);
    return SofteningStep{c.fracture->softening, fractureEnergy(r, test.pull, test.crackArea), r.steps};
  };
  return identifySoftening(controls, target, tolerance, maxIterations, measure, onStep);
}

}  // namespace demix
