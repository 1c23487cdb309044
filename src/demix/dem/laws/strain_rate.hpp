#pragma once
// Strain-rate dependency of the local strengths (Hentz 2003): T and C0 are
// multiplied by a dynamic increase factor (DIF), bilinear in
// log(DIF) - log(strain rate): 1 below a threshold rate, then two straight
// segments. The link's strain rate is its relative normal velocity over
// D_init, smoothed by an infinite-impulse-response (IIR) filter so that the
// oscillations of explicit dynamics do not trigger it. The seed gives the
// form, not the constants: they are scenario keys, and the law is off
// unless given (as for static tests). C0 may have a break rate and slopes
// of its own (the threshold and the filter are shared): one factor for both
// cannot follow the CEB-FIP curves in tension and in compression at once
// (docs/validation.md, "The strain-rate law fitted").
#include <algorithm>
#include <cmath>

namespace demix {

struct StrainRateLaw {
  bool enabled = false;
  double threshold = 1;   ///< rate below which DIF = 1 [1/s]
  double breakRate = 10;  ///< rate where the second segment starts [1/s]
  double slopeLow = 0;    ///< d log(DIF) / d log(rate) between threshold and breakRate [-]
  double slopeHigh = 0;   ///< the same above breakRate [-]
  double filter = 0.01;   ///< weight of the new value in the IIR filter, (0, 1] [-]
  bool cohesionOwn = false;     ///< C0 follows the three below, not T's break and slopes
  double cohesionBreakRate = 10;
  double cohesionSlopeLow = 0;
  double cohesionSlopeHigh = 0;
};

/// Throws InputError naming material.strain_rate_* for bad constants.
void validate(const StrainRateLaw& law);

/// The bilinear factor (>= 1) for a threshold, a break rate and two slopes.
inline double bilinearIncrease(double threshold, double breakRate, double slopeLow, double slopeHigh, double rate) {
  rate = std::abs(rate);
  if (rate <= threshold) return 1.0;
  const double low = std::log(std::min(rate, breakRate) / threshold);
  const double high = rate > breakRate ? std::log(rate / breakRate) : 0.0;
  return std::exp(slopeLow * low + slopeHigh * high);
}

/// The factor on T.
inline double dynamicIncreaseFactor(const StrainRateLaw& law, double rate) {
  if (!law.enabled) return 1.0;
  return bilinearIncrease(law.threshold, law.breakRate, law.slopeLow, law.slopeHigh, rate);
}

/// The factor on C0: T's unless C0 has its own break and slopes.
inline double cohesionIncreaseFactor(const StrainRateLaw& law, double rate) {
  if (!law.enabled || !law.cohesionOwn) return dynamicIncreaseFactor(law, rate);
  return bilinearIncrease(law.threshold, law.cohesionBreakRate, law.cohesionSlopeLow, law.cohesionSlopeHigh, rate);
}

/// One IIR step: filtered <- (1 - a) filtered + a sample.
inline double filterRate(double filtered, double sample, double a) { return filtered + a * (sample - filtered); }

}  // namespace demix
