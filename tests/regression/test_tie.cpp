// The tie in tension of examples/12-tie (seed Figs. 21-24): 1.15 m of
// 100 x 100 mm concrete around one HA12 bar pulled at both ends, past the
// bar's yield. What the bond issue asks of it, with the tolerances here:
//  - the first crack at the concrete's tensile strength: the force within
//    15 % of A_c (1 + n rho) sigma_t, sigma_t = 3.36 MPa the splitting
//    strength of this concrete (docs/validation/tie.md);
//  - a finite number of cracks (3 to 5; 4 when written) that stops growing:
//    none new over the last 40 % of the run, as the bar yields;
//  - their mean spacing between the transfer length l_t = phi / (7.2 rho)
//    and 2 l_t (tie theory), the largest below the fib MC2010 s_r,max =
//    2 (c + l_t) (EC2's is larger);
//  - the bar's stress peaking at the cracks (Figs. 22-23) and the tie
//    stiffer than the bare bar before yield (tension stiffening: 20 % more
//    force on average over 0.5 to 2.5 mm of elongation);
//  - the bar whole, its face strain that of its axis.
// About 2 min on 2 cores.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_fixture.hpp"

using demix::test_support::CommandResult;
using demix::test_support::csvColumns;

namespace {
class RcTie : public demix::test_support::CliTest {};

constexpr double kDiameter = 0.012, kSide = 0.1, kBarLength = 1.25;
constexpr double kSteelE = 210e9, kYield = 550e6, kHardening = 2e9;

double bareBarForce(double elongation) {
  const double strain = elongation / kBarLength, area = M_PI * kDiameter * kDiameter / 4;
  const double stress = strain <= kYield / kSteelE ? kSteelE * strain : kYield + kHardening * (strain - kYield / kSteelE);
  return stress * area;
}
}  // namespace

TEST_F(RcTie, CracksStabiliseAtTheSpacingOfTheCodes) {
  CommandResult r = demix({"run", DEMIX_SOURCE_DIR "/examples/12-tie/tie.toml", "--set", "output.frames=0", "--set",
                           "output.plots=false", "--quiet", "-o", "out"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(std::ifstream(dir_ / "out/summary.json"));
  const auto& bar = j["result"]["bars"][0];
  const double area = M_PI * kDiameter * kDiameter / 4, concrete = kSide * kSide - area;
  const double rho = area / concrete, lt = kDiameter / (7.2 * rho), cover = 0.5 * (kSide - kDiameter);

  const auto c = csvColumns(dir_ / "out/series.csv", {"east_fx", "west_end_ux", "east_end_ux", "rebar_cracks"});
  const std::size_t n = c[0].size();
  ASSERT_GT(n, 100u);
  std::size_t first = 0;
  while (first < n && c[3][first] < 1) ++first;
  ASSERT_LT(first, n) << "no crack";
  const double cracking = concrete * (1 + kSteelE / 30e9 * rho) * 3.36e6;
  EXPECT_NEAR(c[0][first], cracking, 0.15 * cracking);

  const int count = bar["crack_count"].get<int>();
  EXPECT_GE(count, 3);
  EXPECT_LE(count, 5);
  for (std::size_t k = n * 6 / 10; k < n; ++k) EXPECT_LE(c[3][k], c[3][n * 6 / 10]) << "a new crack at sample " << k;
  const auto& s = bar["crack_spacing"];
  EXPECT_GE(s["mean"].get<double>(), lt);
  EXPECT_LE(s["mean"].get<double>(), 2 * lt);
  EXPECT_LE(s["max"].get<double>(), 2 * (cover + lt));

  // The stress at each crack (the largest within 25 mm of it) tops the
  // least between it and its neighbours by 10 % or more.
  const auto p = csvColumns(dir_ / "out/bar_profile.csv", {"time", "position", "axial_stress"});
  const double last = p[0].back();
  std::vector<double> x, stress;
  for (std::size_t k = 0; k < p[0].size(); ++k)
    if (p[0][k] == last) x.push_back(p[1][k]), stress.push_back(p[2][k]);
  std::vector<double> at;
  for (const auto& crack : bar["cracks"]) at.push_back(crack["position"].get<double>());
  for (std::size_t q = 0; q + 1 < at.size(); ++q) {
    double peak = 0, least = INFINITY;
    for (std::size_t k = 0; k < x.size(); ++k) {
      if (std::abs(x[k] - at[q]) < 0.025) peak = std::max(peak, stress[k]);
      if (x[k] > at[q] && x[k] < at[q + 1]) least = std::min(least, stress[k]);
    }
    EXPECT_GT(peak, 1.1 * least) << "crack at " << at[q];
  }

  // Tension stiffening: over elongations of 0.5 to 2.5 mm, before yield,
  // the tie carries on average 20 % more than the bare bar (35 % when
  // written; the cracks'
  // saw teeth dip to it).
  double tie = 0, bare = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double elongation = c[2][k] - c[1][k];
    if (elongation >= 0.5e-3 && elongation <= 2.5e-3) tie += c[0][k], bare += bareBarForce(elongation);
  }
  EXPECT_GT(tie, 1.2 * bare);

  // The bar is pulled straight, so its face strain is its axis' strain:
  // at least the mean strain at the end (the strain peaks at the cracks),
  // and its largest plastic strain plus at most the elastic part of its
  // stress (its bending is slight). It does not break.
  const double meanStrain = (c[2][n - 1] - c[1][n - 1]) / kBarLength;
  ASSERT_GT(meanStrain, 0);
  int bars = 0;
  for (const auto& part : j["result"]["fe_parts"])
    if (part.contains("broken_elements")) {
      ++bars;
      const double face = part["largest_face_strain"].get<double>();
      const double plastic = part["largest_plastic_strain"].get<double>();
      EXPECT_EQ(part["broken_elements"].get<int>(), 0);
      EXPECT_GE(face, meanStrain);
      EXPECT_GE(face, plastic);
      EXPECT_LT(face, plastic + 2 * kYield / kSteelE);
    }
  EXPECT_EQ(bars, 1);
}
