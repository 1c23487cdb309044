#include "demix/calibration/bond_calibration.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "demix/core/error.hpp"
#include "demix/coupling/bond_links.hpp"
#include "demix/coupling/fe_setup.hpp"

namespace demix {

double BondSlipCurve::peakStress() const {
  return stress.empty() ? 0.0 : *std::max_element(stress.begin(), stress.end());
}

double BondSlipCurve::slipAtPeak() const {
  if (stress.empty()) return 0;
  return slip[std::size_t(std::max_element(stress.begin(), stress.end()) - stress.begin())];
}

double curveError(const BondSlipCurve& curve, const BondSlipEnvelope& law) {
  std::vector<double> s{0}, tau{0};  // the test starts unloaded
  for (std::size_t k = 0; k < curve.slip.size(); ++k)
    if (curve.slip[k] > s.back()) s.push_back(curve.slip[k]), tau.push_back(curve.stress[k]);
  if (s.back() < law.s3)
    throw InputError(fmt::format("the pull-out ends at a free-end slip of {:.3g} mm, short of s3 = {:.3g} mm: the "
                                 "curve error runs to s3; lengthen loading.duration",
                                 1e3 * s.back(), 1e3 * law.s3));
  constexpr int kSlips = 200;
  double sum = 0;
  std::size_t j = 1;
  for (int k = 1; k <= kSlips; ++k) {
    const double at = k == kSlips ? law.s3 : law.s3 * k / kSlips;
    while (j + 1 < s.size() && s[j] < at) ++j;  // s[j - 1] < at <= s[j]
    const double w = (at - s[j - 1]) / (s[j] - s[j - 1]);
    const double d = ((1 - w) * tau[j - 1] + w * tau[j] - law(at)) / law.tauMax;
    sum += d * d;
  }
  return std::sqrt(sum / kSlips);
}

std::size_t pulledBarLaw(const PullOutTest& test) {
  const FemSection& fem = test.loading.fem;
  auto drive = std::find_if(fem.drives.begin(), fem.drives.end(), [&](const auto& d) { return d.name == test.pull; });
  if (drive == fem.drives.end()) throw InputError("calibration.pull_drive: no [[fem.drive]] is named '" + test.pull + "'");
  const int law = fem.bondLawOf(drive->part);
  if (law < 0) throw InputError("calibration.pull_drive: no bond law bonds bar '" + drive->part + "', which it pulls");
  return std::size_t(law);
}

BondCalibration calibrateBond(const Assembly& sample, const MicroMacroParams& material, const PullOutTest& test,
                              const DemControls& controls, const std::vector<double>& interactionFactors,
                              const std::vector<double>& slipStiffnesses, const TetMesh* mesh,
                              const std::function<void(const PullOutStep&)>& onStep, const LoopHooks& hooks) {
  const std::size_t law = pulledBarLaw(test);
  const BondSlipEnvelope envelope = bondParams(test.loading.fem.bonds[law]).envelope;
  const auto& drives = test.loading.fem.drives;
  const auto& spec = *std::find_if(drives.begin(), drives.end(), [&](const auto& d) { return d.name == test.pull; });
  if (!(spec.velocity.norm() > 0)) throw InputError("calibration.pull_drive: drive '" + test.pull + "' does not move");
  const Vec3 direction = spec.velocity.normalized();
  std::vector<FeProbeSpec> probe;
  for (const auto& p : test.loading.fem.probes)
    if (p.name == test.freeEnd) probe.push_back(p);
  if (probe.empty()) throw InputError("calibration.free_end: no [[fem.probe]] is named '" + test.freeEnd + "'");
  if (!(test.diameter > 0 && test.bondedLength > 0))
    throw InputError("calibration.pull_drive: drive '" + test.pull + "' must pull a [[fem.bar]] bonded over "
                     "calibration.bonded_length > 0");
  const double surface = std::numbers::pi * test.diameter * test.bondedLength;

  BondCalibration c;
  c.error = INFINITY;
  for (double factor : interactionFactors)
    for (double stiffness : slipStiffnesses) {
      PullOutTest t = test;
      t.loading.fem.bonds[law].interactionFactor = factor;
      t.loading.fem.bonds[law].slipStiffness = stiffness;
      ZoneModel z = buildZoneModel(sample, material, t.loading, controls, mesh, hooks.note);
      const FeModel& fe = *z.model.fem();
      std::size_t drive = 0;
      while (fe.drives[drive].name != test.pull) ++drive;
      const FeProbe freeEnd = resolveProbes(fe, probe).front();
      PullOutStep step;
      step.interactionFactor = factor, step.slipStiffness = stiffness;
      step.bondLinks = int(z.model.bond()->size());
      LoopHooks h = hooks;
      h.sample = [&](const Model&, const Energies&) {
        step.curve.stress.push_back(std::abs(fe.drives[drive].reaction.dot(direction)) / surface);
        step.curve.slip.push_back(std::abs(freeEnd.meanDisplacement(fe).dot(direction)));
      };
      step.steps = runZoneModel(z, h).steps;
      step.peakStress = step.curve.peakStress();
      step.slipAtPeak = step.curve.slipAtPeak();
      step.error = curveError(step.curve, envelope);
      if (!std::isfinite(step.error))
        throw InputError(fmt::format("the pull-out with lambda_a = {:g} gave no finite curve error (the run went wrong)", factor));
      if (step.error < c.error) c.interactionFactor = factor, c.slipStiffness = stiffness, c.error = step.error;
      c.history.push_back(step);
      if (onStep) onStep(c.history.back());
    }
  return c;
}

}  // namespace demix
