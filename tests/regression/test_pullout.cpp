// The pull-out of examples/11-pull-out, to just past the peak (2.5 ms of
// the 6 ms): the mean bond stress F / (pi phi 5 phi) reaches the MC2010
// curve's tau_max = 12.5 MPa within 10 %, and 95 % of its peak at a
// free-end slip within 25 % of s1 = 1 mm (the targets of the bond issue;
// the whole curve is in docs/validation.md). About 40 s on 2 cores.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli_fixture.hpp"

using demix::test_support::CommandResult;

namespace {
class PullOut : public demix::test_support::CliTest {};
}  // namespace

TEST_F(PullOut, Ha12ReachesTheModelCodeBondStrength) {
  CommandResult r = demix({"run", DEMIX_SOURCE_DIR "/examples/11-pull-out/ha12.toml", "--set", "loading.duration=2.5e-3",
                           "--set", "output.frames=0", "--set", "output.plots=false", "--quiet", "-o", "out"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto c = demix::test_support::csvColumns(dir_ / "out/series.csv", {"pull_fy", "free_end_uy"});
  const double surface = M_PI * 0.012 * 0.060;
  double peak = 0;
  for (double f : c[0]) peak = std::max(peak, std::abs(f) / surface);
  EXPECT_NEAR(peak, 12.5e6, 0.10 * 12.5e6);
  // The bond report's own figure, the bar's bond force over its bonded
  // surface, is that mean bond stress once the bar is in equilibrium.
  const auto j = nlohmann::json::parse(std::ifstream(dir_ / "out/summary.json"));
  EXPECT_NEAR(j["result"]["bars"][0]["peak_mean_bond_stress"].get<double>(), peak, 0.05 * peak);
  std::size_t k = 0;
  while (std::abs(c[0][k]) / surface < 0.95 * peak) ++k;
  EXPECT_NEAR(std::abs(c[1][k]), 1e-3, 0.25e-3);
}
