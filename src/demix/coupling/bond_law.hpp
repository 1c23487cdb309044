#pragma once
// The steel-concrete bond laws of one link (seed Eqs. (6)-(7), Fig. 18),
// as pure functions of the link's history: a normal spring, brittle in
// tension and elastic-plastic in compression, and a tangential spring
// whose stress follows a bond-stress / slip envelope from pull-out tests
// (fib Model Code 2010 for ribbed bars). The two stay independent, as in
// the seed. The links that carry them, their geometry and their forces on
// the bar come with the bond contributor (docs/extending.md).
#include <string>

namespace demix {

enum class BondConfinement { Confined, Unconfined };  ///< pull-out failure / splitting (MC2010 Table 6.1-1)
enum class BondCondition { Good, Other };              ///< casting position of the bar

/// Bond stress tau against slip s: a power rise to tau_max at s1, a
/// plateau to s2, a linear fall to tau_f at s3, then tau_f [Pa, m].
struct BondSlipEnvelope {
  double tauMax = 0;  ///< [Pa]
  double s1 = 0, s2 = 0, s3 = 0;  ///< [m], 0 < s1 <= s2 <= s3
  double alpha = 0.4;  ///< exponent of the rise [-]
  double tauF = 0;     ///< residual bond stress [Pa]

  /// The fib Model Code 2010 curve (Table 6.1-1) for a concrete of
  /// characteristic strength fck [Pa]: confined (pull-out failure) tau_max
  /// = 2.5 sqrt(fck), s1 = 1 mm, s2 = 2 mm, s3 = the clear rib spacing,
  /// tau_f = 0.4 tau_max; unconfined (splitting) tau_max = 2.0 sqrt(fck),
  /// s1 = s2 = 0.6 mm, s3 = 1.0 mm, tau_f = 0.15 tau_max (MC90's values,
  /// which MC2010 keeps for splitting). Other bond conditions halve tau_max
  /// (and so tau_f); confined: s1 = 1.8 mm, s2 = 3.6 mm; unconfined:
  /// s3 = 2.5 mm. fck in MPa inside the square roots, as the code writes
  /// them. The numbers are those of ../shared/REFERENCE.md section 6, some
  /// of them recalled: check them against the code's Table 6.1-1.
  static BondSlipEnvelope modelCode2010(double fck, BondConfinement confinement, BondCondition condition,
                                        double clearRibSpacing);
  /// The fib Model Code 2010 curve of a smooth (plain) bar, hot rolled:
  /// tau_max = tau_f = 0.1 sqrt(fck) (good bond; 0.05 sqrt(fck) for other
  /// conditions), s1 = s2 = s3 = 0.01 mm, alpha = 0.5: the adhesion is
  /// gone at once and friction stays. Recalled, as the ribbed values are.
  static BondSlipEnvelope modelCode2010Smooth(double fck, BondCondition condition);
  /// tau(|s|) [Pa].
  double operator()(double slip) const;
  /// Throws InputError naming `where` for a shape the law cannot follow.
  void validate(const std::string& where) const;
};

/// History of a link's tangential spring.
struct BondSlipState {
  double slip = 0;      ///< slip at the last update [m]
  double stress = 0;    ///< bond stress then [Pa], signed as the slip
  double maxSlip = 0;   ///< largest |slip| so far [m]: the damage of the softening branch
};

/// Bond stress for a new slip: elastic with `stiffness` [Pa/m] from the
/// last state (unloading and reloading at the initial stiffness), capped by
/// the envelope: on its rising part and plateau by tau(|s|), on its falling
/// part by tau(largest slip so far), so that reloading after a slip into
/// the softening branch does not climb back to tau_max (seed Fig. 20).
/// Updates `state` and returns the signed stress [Pa].
double bondSlipStress(const BondSlipEnvelope& envelope, double stiffness, double slip, BondSlipState& state);

/// History of a link's normal spring.
struct BondNormalState {
  double plasticOffset = 0;  ///< permanent shortening from crushing [m] (<= 0)
  bool broken = false;       ///< failed in tension: for ever
};

/// Normal force of Eq. (6), F_N = -K_N (h - h0 - offset), positive in
/// tension: brittle past `tensileForce` (then zero for ever), perfectly
/// plastic at -`compressiveForce` in compression, elastic unloading.
double bondNormalForce(double stiffness, double tensileForce, double compressiveForce, double extension,
                       BondNormalState& state);

}  // namespace demix
