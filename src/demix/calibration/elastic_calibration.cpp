#include "demix/calibration/elastic_calibration.hpp"

#include <algorithm>
#include <cmath>

#include "demix/core/error.hpp"

namespace demix {

MicroMacroParams paramsFromRatios(double E, double nu, double rho, double s) {
  MicroMacroParams p;
  p.youngModulus = E;
  p.poissonRatio = nu;
  p.alpha = (1 - rho * (1 + nu)) / nu;
  p.beta = p.gamma = (1 + p.alpha) / (s * (2 + nu - p.alpha * nu));
  return p;
}

ElasticCalibration calibrateElastic(const Assembly& sample, const ElasticTargets& t, const LabTestSpec& test,
                                    const DemControls& controls,
                                    const std::function<void(const CalibrationStep&)>& onStep) {
  const double E = t.youngModulus, nu = t.poissonRatio;
  if (!(E > 0)) throw InputError("material.young_modulus must be positive for a calibration");
  if (!(nu > 0 && nu < 0.5))
    throw InputError("material.poisson_ratio must lie in (0, 0.5) for a calibration (it sets K_S / K_N)");
  ElasticCalibration out;
  // Affine (Voigt) estimate for normal + shear springs: nu = (1 - rho) / (4 + rho).
  double logRho = std::log(std::clamp((1 - 4 * nu) / (1 + nu), 0.02, 0.95));
  double scale = 1.0;
  double prevLog = 0, prevNu = 0;
  auto run = [&](double lr) {
    CalibrationStep step;
    step.shearRatio = std::exp(lr);
    step.scale = scale;
    step.params = paramsFromRatios(E, nu, step.shearRatio, scale);
    step.test = runLabTest(sample, step.params, test, controls);
    out.history.push_back(step);
    if (onStep) onStep(step);
    scale *= E / step.test.youngModulus;  // E is linear in s at fixed rho
    return step.test.poissonRatio;
  };
  for (int it = 0; it < t.maxIterations; ++it) {
    const double measured = run(logRho);
    if (std::abs(measured - nu) <= t.tolerance * nu) {
      out.converged = true;
      break;
    }
    double next;
    if (it == 0) {
      next = logRho + (measured > nu ? 0.4 : -0.4);  // nu falls as rho grows
    } else {
      const double slope = (measured - prevNu) / (logRho - prevLog);
      next = slope < 0 ? logRho + (nu - measured) / slope : logRho + (measured > nu ? 0.4 : -0.4);
    }
    next = std::clamp(next, logRho - 1.4, logRho + 1.4);
    next = std::min(next, std::log(0.999));
    prevLog = logRho;
    prevNu = measured;
    logRho = next;
  }
  // Verify with the final scale: E should now match, nu stay.
  const double rho = out.converged ? std::exp(logRho) : out.history.back().shearRatio;
  out.params = paramsFromRatios(E, nu, rho, scale);
  LabTestResult check = runLabTest(sample, out.params, test, controls);
  CalibrationStep last{rho, scale, out.params, check};
  out.history.push_back(last);
  if (onStep) onStep(last);
  out.youngModulus = check.youngModulus;
  out.poissonRatio = check.poissonRatio;
  out.converged = out.converged && std::abs(check.youngModulus - E) <= t.tolerance * E &&
                  std::abs(check.poissonRatio - nu) <= t.tolerance * nu;
  return out;
}

}  // namespace demix
