// The pull-out of examples/11-pull-out through the pull-out stage of
// demix calibrate, with two candidates, lambda_a = 1.5 and 2, the whole 8
// ms of pull (the free end past s3 = 7 mm). The stage must pick 2, whose
// curve follows the MC2010 law given (curve error 1.4 % when written, 6.5 %
// for 1.5, which links too few DEs), and write it where a scenario reads
// it. On the chosen curve, the targets of the bond issue: the mean bond
// stress F / (pi phi 5 phi) reaches tau_max = 12.5 MPa within 10 %, and 95
// % of its peak at a free-end slip within 25 % of s1 = 1 mm. The bond
// report's peak mean bond stress of a run matches F / (pi phi l_b). About
// 1.5 min on 2 cores.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli_fixture.hpp"

using demix::test_support::CommandResult;
using demix::test_support::csvColumns;

namespace {
class PullOut : public demix::test_support::CliTest {};
}  // namespace

TEST_F(PullOut, CalibrateFindsLambdaAOfTheModelCodeCurve) {
  CommandResult r = demix({"calibrate", DEMIX_SOURCE_DIR "/examples/11-pull-out/ha12.toml", "--set",
                           "calibration.interaction_factors=[1.5, 2]", "--quiet", "-o", "cal"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(std::ifstream(dir_ / "cal/summary.json"));
  // The chosen curve within 3 % RMS of the law (1.36 % when written), and
  // lambda_a = 1.5 at least twice as far (6.45 %): a choice, not a tie.
  EXPECT_EQ(j["interaction_factor"].get<double>(), 2.0);
  EXPECT_LT(j["curve_error"].get<double>(), 0.03);
  EXPECT_GT(j["tests"][0]["curve_error"].get<double>(), 2 * j["curve_error"].get<double>());
  EXPECT_NE(read("cal/calibration.toml").find("[bond]\ninteraction_factor = 2"), std::string::npos);

  const auto c = csvColumns(dir_ / "cal/pullout_curves.csv", {"test", "free_end_slip", "mean_bond_stress"});
  std::vector<double> slip, tau;
  for (std::size_t k = 0; k < c[0].size(); ++k)
    if (c[0][k] == 2) slip.push_back(c[1][k]), tau.push_back(c[2][k]);
  ASSERT_FALSE(tau.empty());
  const double peak = *std::max_element(tau.begin(), tau.end());
  EXPECT_NEAR(peak, 12.5e6, 0.10 * 12.5e6);
  std::size_t k = 0;
  while (tau[k] < 0.95 * peak) ++k;
  EXPECT_NEAR(slip[k], 1e-3, 0.25e-3);

  // A run's bond report: the bar's bond force over its bonded surface is
  // F / (pi phi l_b) once the bar is in equilibrium.
  r = demix({"run", DEMIX_SOURCE_DIR "/examples/11-pull-out/ha12.toml", "--set", "loading.duration=2.5e-3", "--set",
             "output.frames=0", "--set", "output.plots=false", "--quiet", "-o", "run"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto run = nlohmann::json::parse(std::ifstream(dir_ / "run/summary.json"));
  const auto f = csvColumns(dir_ / "run/series.csv", {"pull_fy"});
  double force = 0;
  for (double x : f[0]) force = std::max(force, std::abs(x));
  EXPECT_NEAR(run["result"]["bars"][0]["peak_mean_bond_stress"].get<double>(), force / (M_PI * 0.012 * 0.06),
              0.05 * force / (M_PI * 0.012 * 0.06));
}
