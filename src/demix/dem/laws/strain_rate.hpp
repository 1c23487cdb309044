#pragma once
// Strain-rate dependency of the local strengths (Hentz 2003): T and C0 are
// multiplied by a dynamic increase factor (DIF), bilinear in
// log(DIF) - log(strain rate): 1 below a threshold rate, then two straight
// segments. The link's strain rate is its relative normal velocity over
// D_init, smoothed by an infinite-impulse-response (IIR) filter so that the
// oscillations of explicit dynamics do not trigger it. The seed gives the
// form, not the constants: they are scenario keys, and the law is off
// unless given (as for static tests).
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
};

/// Throws InputError naming material.strain_rate_* for bad constants.
void validate(const StrainRateLaw& law);

inline double dynamicIncreaseFactor(const StrainRateLaw& law, double rate) {
  rate = std::abs(rate);
  if (!law.enabled || rate <= law.threshold) return 1.0;
  const double low = std::log(std::min(rate, law.breakRate) / law.threshold);
  const double high = rate > law.breakRate ? std::log(rate / law.breakRate) : 0.0;
  return std::exp(law.slopeLow * low + law.slopeHigh * high);
}

/// One IIR step: filtered <- (1 - a) filtered + a sample.
inline double filterRate(double filtered, double sample, double a) { return filtered + a * (sample - filtered); }

}  // namespace demix
