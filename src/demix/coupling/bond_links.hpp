#pragma once
// Steel-concrete bond links (seed Figs. 17 and 19): each concrete DE whose
// centre lies within D_int = lambda_a R_a of a rebar's axis, and projects
// onto it, is tied to the bar by one link, with two points on the bar:
//  - P_S, the material point where the link was made (an element and a
//    parameter along it): it moves with the bar;
//  - P_N, the DE centre's current orthogonal projection: it slides along the
//    bar, onto the next element under large slip.
// The normal spring acts along P_N -> DE (Eq. (6)), the tangential one
// along the bar with the slip u_S from P_S to P_N measured along the bar
// (Eq. (7)); their laws are in bond_law.hpp. The forces on the bar go to
// the two nodes of the element under P_N by the lever rule, and a pair of
// reactions R_m, R_n normal to the bar balances the moment of the
// tangential force about the axis (Fig. 19b): forces and moments on DE plus
// bar sum to zero.
//
// Link surface: the bar surface pi d L of each element is shared among the
// links made on it in proportion to their DE's radius, and an element with
// no link, between the bar's first and last linked elements, gives its
// surface to the nearest element that has some (the earlier of two), so that
// a bar's links together stand for its whole bonded surface, and a large DE
// (which covers more of it) carries more.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "demix/coupling/bond_law.hpp"
#include "demix/core/exact_sum.hpp"
#include "demix/core/state_archive.hpp"
#include "demix/dem/particles.hpp"
#include "demix/fem/fe_model.hpp"
#include "demix/fem/fe_spec.hpp"

namespace demix {

struct BondParams {
  double interactionFactor = 1.5;  ///< lambda_a: links reach D_int = lambda_a R_a from the axis [-]
  BondSlipEnvelope envelope;       ///< tau(s) [Pa]
  double slipStiffness = 0;        ///< initial slope of tau(s), unloading and reloading [Pa/m]
  double normalStiffness = 0;      ///< K_N per unit bond surface [Pa/m]
  double tensileStrength = 0;      ///< normal stress at which a link breaks in tension [Pa]
  double compressiveStrength = 0;  ///< normal stress at which it crushes [Pa]
  std::optional<Box3> within;      ///< only DEs whose centre lies in this box (a sleeve elsewhere) [m]
  std::vector<std::string> bars;   ///< the bars it applies to; empty: every bar no other law names
};

/// From the scenario's [fem.bond] (fem/fe_spec.hpp).
BondParams bondParams(const FeBondSpec& spec);

struct BondLinks {
  std::vector<BondParams> laws;
  std::vector<int> lawOfPart;  ///< per FeModel part: its law, -1 for none
  // Per link: the DE, the bar (FeModel::parts index), P_S, P_N, constants.
  std::vector<int> de;
  std::vector<int> part;
  std::vector<int> homeElement;        ///< element of P_S
  std::vector<double> homeParameter;   ///< P_S = (1 - xi) x_m + xi x_n on it [-]
  std::vector<int> element;            ///< element of P_N (slides)
  std::vector<double> parameter;       ///< xi of P_N on it [-]
  std::vector<double> restDistance;    ///< h0 [m]
  std::vector<double> area;            ///< bar surface it stands for [m^2]
  std::vector<BondSlipState> slip;
  std::vector<BondNormalState> normal;
  std::vector<std::uint8_t> released;  ///< gone for good: broken in tension, its DE beyond D_int
  // Results of the last update, per link.
  std::vector<Vec3> forceOnDe;                 ///< [N]
  std::vector<std::array<Vec3, 2>> nodeForce;  ///< on the nodes of `element` [N]
  std::vector<double> slipNow, normalForce;    ///< u_S [m], F_N positive in tension [N]
  std::vector<double> openingNow;              ///< h - h0 [m]
  std::vector<double> work;                    ///< done on the link since the start (trapezoids) [J]
  /// Per DE, its links in CSR form (increasing link order).
  std::vector<int> deStart, deLinks;

  std::size_t size() const { return de.size(); }
  void archive(StateArchive& a);
};

/// One link per DE and bar (Fig. 17): to the element whose clamped
/// projection of the DE centre is nearest, within D_int of the axis. A DE
/// beyond a bar's end (its projection off the end element) gets none; one
/// in the wedge of a bend, which projects onto neither element, gets one to
/// the joint. Each bar follows the law that names it, or the one that names
/// no bar. InputError naming the bar if a bar it bonds gets no link, and
/// naming the law if it names a bar that does not exist.
BondLinks createBondLinks(const FeModel& fe, const Particles& p, const std::vector<BondParams>& laws);
inline BondLinks createBondLinks(const FeModel& fe, const Particles& p, const BondParams& law) {
  return createBondLinks(fe, p, std::vector<BondParams>{law});
}

/// Forces of every link at time t: per link in parallel, then the nodes'
/// shares added to fe.nodes.force in link order.
void computeBondForces(BondLinks& b, const Particles& p, FeModel& fe);
/// Its two halves. The links' forces, of those whose DE is `owned` (empty:
/// every link; spread over processes, a link is computed where its DE is).
void computeBondLinkForces(BondLinks& b, const Particles& p, const FeModel& fe,
                           const std::vector<std::uint8_t>& owned = {});
/// Every link's nodeForce onto fe.nodes.force, in link order: the same sums
/// on any number of threads and processes.
void addBondNodeForces(const BondLinks& b, FeModel& fe);

/// Energy stored in the links' springs [J] (elastic parts), exactly summed
/// over the links whose DE is `owned` (empty: all).
ExactSum bondEnergy(const BondLinks& b, const std::vector<std::uint8_t>& owned);
inline double bondEnergy(const BondLinks& b) { return bondEnergy(b, {}).value(); }
/// Energy the links have dissipated: the work done on them less what they
/// store [J].
ExactSum bondDissipation(const BondLinks& b, const std::vector<std::uint8_t>& owned);
inline double bondDissipation(const BondLinks& b) { return bondDissipation(b, {}).value(); }

/// Every array with one entry per link that a step changes, for gathering
/// a run spread over processes (a link's entries are current where its DE is).
template <class Visit>
void forEachBondLinkState(BondLinks& b, Visit&& visit) {
  visit(b.element), visit(b.parameter), visit(b.slip), visit(b.normal), visit(b.released), visit(b.forceOnDe);
  visit(b.nodeForce), visit(b.slipNow), visit(b.normalForce), visit(b.openingNow), visit(b.work);
}

}  // namespace demix
