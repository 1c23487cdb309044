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

/// The bilinear factor (>= 1) for a threshold, a break rate and two slopes:
/// exp(s_low log(min(rate, break) / threshold) + s_high log(max(rate, break) / break)).
/// log(break / threshold) is taken once, and a flat first segment costs
/// nothing: the links pay one log and one exp at most, with the same bits.
struct BilinearIncrease {
  double threshold, breakRate, slopeLow, slopeHigh;
  double lowAtBreak;  ///< log(breakRate / threshold)

  BilinearIncrease(double threshold_, double breakRate_, double slopeLow_, double slopeHigh_)
      : threshold(threshold_), breakRate(breakRate_), slopeLow(slopeLow_), slopeHigh(slopeHigh_),
        lowAtBreak(std::log(breakRate_ / threshold_)) {}

  double operator()(double rate) const {
    rate = std::abs(rate);
    if (rate <= threshold) return 1.0;
    // s_high times a zero high segment adds a zero, and exp(0) is 1.
    if (rate <= breakRate) return slopeLow == 0 ? 1.0 : std::exp(slopeLow * std::log(rate / threshold));
    return std::exp(slopeLow * lowAtBreak + slopeHigh * std::log(rate / breakRate));  // a NaN rate too
  }
};

/// T's factor as a function of the rate, for a law that is on.
inline BilinearIncrease tensileIncrease(const StrainRateLaw& law) {
  return {law.threshold, law.breakRate, law.slopeLow, law.slopeHigh};
}

/// C0's factor, for a law that is on: T's unless C0 has its own break and slopes.
inline BilinearIncrease cohesionIncrease(const StrainRateLaw& law) {
  if (!law.cohesionOwn) return tensileIncrease(law);
  return {law.threshold, law.cohesionBreakRate, law.cohesionSlopeLow, law.cohesionSlopeHigh};
}

/// The factor on T.
inline double dynamicIncreaseFactor(const StrainRateLaw& law, double rate) {
  return law.enabled ? tensileIncrease(law)(rate) : 1.0;
}

/// One IIR step: filtered <- (1 - a) filtered + a sample.
inline double filterRate(double filtered, double sample, double a) { return filtered + a * (sample - filtered); }

}  // namespace demix
