#include "demix/coupling/bond_law.hpp"

#include <algorithm>
#include <cmath>

#include "demix/core/error.hpp"

namespace demix {

BondSlipEnvelope BondSlipEnvelope::modelCode2010(double fck, BondConfinement confinement, BondCondition condition,
                                                 double clearRibSpacing) {
  const double root = std::sqrt(fck / 1e6) * 1e6;  // sqrt(fck) with fck in MPa, back to Pa
  const bool good = condition == BondCondition::Good;
  BondSlipEnvelope e;
  if (confinement == BondConfinement::Confined) {
    e.tauMax = (good ? 2.5 : 1.25) * root;
    e.s1 = good ? 1.0e-3 : 1.8e-3;
    e.s2 = good ? 2.0e-3 : 3.6e-3;
    e.s3 = clearRibSpacing;
    e.tauF = 0.4 * e.tauMax;
  } else {
    e.tauMax = (good ? 2.0 : 1.0) * root;
    e.s1 = e.s2 = 0.6e-3;
    e.s3 = good ? 1.0e-3 : 2.5e-3;
    e.tauF = 0.15 * e.tauMax;
  }
  e.alpha = 0.4;
  return e;
}

BondSlipEnvelope BondSlipEnvelope::modelCode2010Smooth(double fck, BondCondition condition) {
  BondSlipEnvelope e;
  e.tauMax = e.tauF = (condition == BondCondition::Good ? 0.1 : 0.05) * std::sqrt(fck / 1e6) * 1e6;
  e.s1 = e.s2 = e.s3 = 0.01e-3;
  e.alpha = 0.5;
  return e;
}

double BondSlipEnvelope::operator()(double slip) const {
  const double s = std::abs(slip);
  if (s <= s1) return tauMax * std::pow(s / s1, alpha);
  if (s <= s2) return tauMax;
  if (s <= s3) return tauMax - (tauMax - tauF) * (s - s2) / (s3 - s2);
  return tauF;
}

void BondSlipEnvelope::validate(const std::string& where) const {
  auto bad = [&](const std::string& what) { throw InputError(where + ": " + what); };
  if (!(tauMax > 0 && std::isfinite(tauMax))) bad("tau_max must be positive");
  if (!(s1 > 0 && s1 <= s2 && s2 <= s3 && std::isfinite(s3))) bad("the slips must satisfy 0 < s1 <= s2 <= s3");
  if (!(tauF >= 0 && tauF <= tauMax)) bad("tau_f must lie in [0, tau_max]");
  if (!(alpha > 0 && alpha <= 1)) bad("alpha must lie in (0, 1]");
}

double bondSlipStress(const BondSlipEnvelope& envelope, double stiffness, double slip, BondSlipState& state) {
  state.maxSlip = std::max(state.maxSlip, std::abs(slip));
  // The envelope at the largest slip bounds the stress both ways: the
  // first loading follows tau(s); after unloading the bound stays, so a
  // reloading climbs elastically to it and then follows the envelope again
  // as the slip grows past its largest value.
  const double bound = envelope(state.maxSlip);
  const double trial = state.stress + stiffness * (slip - state.slip);
  state.stress = std::clamp(trial, -bound, bound);
  state.slip = slip;
  return state.stress;
}

double bondNormalForce(double stiffness, double tensileForce, double compressiveForce, double extension,
                       BondNormalState& state) {
  if (state.broken) return 0.0;
  const double f = stiffness * (extension - state.plasticOffset);
  if (f > tensileForce) {
    state.broken = true;
    return 0.0;
  }
  if (f < -compressiveForce) {  // crushing: the spring keeps -F_c and shortens for good
    state.plasticOffset = extension + compressiveForce / stiffness;
    return -compressiveForce;
  }
  return f;
}

}  // namespace demix
