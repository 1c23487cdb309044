// The command line end to end, as a user runs it: a small padding job and
// its files, and bad input that must fail cleanly without leaving results.
#include <gtest/gtest.h>

#include "cli_fixture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "demix/io/scenario.hpp"

namespace fs = std::filesystem;

using Cli = demix::test_support::CliTest;
using demix::test_support::CommandResult;
using demix::ScenarioKey;
using demix::scenarioKeys;

TEST_F(Cli, PackWritesAssemblyVtkMetricsAndPlots) {
  write("box.toml",
        "title = \"small box\"\n[geometry]\nshape = \"box\"\nsize = [0.05, 0.05, 0.1]\ntets_per_edge = 3\n"
        "[output]\ndirectory = \"out\"\n");
  CommandResult r = demix("pack box.toml");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"summary.json", "assembly.dea", "mesh.msh", "spheres.vtu", "mesh.vtu",
                        "radius_histogram.png", "rosettes.png"})
    EXPECT_TRUE(fs::exists(dir_ / "out" / f)) << f;
  EXPECT_FALSE(fs::exists(dir_ / "out.partial"));
  auto j = nlohmann::json::parse(std::ifstream(dir_ / "out/summary.json"));
  EXPECT_EQ(j["command"], "pack");
  const auto& m = j["metrics"];
  // This box holds about 3,900 DEs at a solid fraction of 0.65: the floors
  // only check that a real padding came out (the figures are tested in test_packing).
  EXPECT_GT(m["count"].get<int>(), 100);
  EXPECT_GT(m["solid_fraction"].get<double>(), 0.5);
  EXPECT_LT(m["max_overlap"].get<double>(), 1e-4);
  EXPECT_EQ(m["rosettes"].size(), 3u);
  // The saved assembly answers the same metrics through `demix metrics`.
  CommandResult again = demix("metrics out/assembly.dea --mesh out/mesh.msh --range 1.2");
  ASSERT_EQ(again.status, 0) << again.err;
  auto mj = nlohmann::json::parse(std::ifstream(dir_ / "stdout.txt"));
  EXPECT_EQ(mj["count"], m["count"]);
  EXPECT_EQ(mj["links"], m["links"]);
  EXPECT_DOUBLE_EQ(mj["solid_fraction"].get<double>(), m["solid_fraction"].get<double>());
}

TEST_F(Cli, BadInputFailsWithOneMessageAndNoResult) {
  struct Case {
    std::string scenario, expected;
  };
  const std::vector<Case> cases = {
      {"[packing]\nrmin = 0.01\nrmax = 0.005\n", "rmin must be smaller than rmax"},
      {"[geometry]\nelement_size = -0.01\n", "key 'geometry.element_size'"},
      {"[geometry]\nshape = \"mesh_file\"\nfile = \"missing.msh\"\n", "missing.msh: mesh file not found"},
      {"[geometry]\nshape = \"mesh_file\"\nfile = \"flat.msh\"\n", "no tetrahedra"},
      {"[geometry]\nshape = \"box\"\ncolour = \"grey\"\n", "key 'geometry.colour'"},
      {"[geometry]\nshape = \"box\"\ntet_per_edge = 3\n", "did you mean 'geometry.tets_per_edge'?"},
  };
  write("flat.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n3\n"
                    "0 0 0\n1 0 0\n0 1 0\n$EndNodes\n$Elements\n1 1 1 1\n2 1 2 1\n1 1 2 3\n$EndElements\n");
  for (const auto& c : cases) {
    write("bad.toml", c.scenario + "[output]\ndirectory = \"out\"\n");
    CommandResult r = demix("pack bad.toml");
    EXPECT_EQ(r.status, 2) << c.scenario;
    EXPECT_NE(r.err.find("demix: error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << c.scenario;
    EXPECT_FALSE(fs::exists(dir_ / "out.partial")) << c.scenario;
  }
  EXPECT_EQ(demix("pack nowhere.toml").status, 2);
}

TEST_F(Cli, RunAndCalibrateOnASmallSample) {
  write("c.toml",
        "[geometry]\nshape = \"box\"\nsize = [0.04, 0.04, 0.08]\ntets_per_edge = 2\n"
        "[material]\ndensity = 2400\nyoung_modulus = 30e9\npoisson_ratio = 0.2\n"
        "[loading]\ntest = \"compression\"\ntransits = 10\n[calibration]\ntolerance = 0.01\n"
        "[output]\ndirectory = \"cal\"\nframes = 2\n");
  CommandResult c = demix("calibrate c.toml");
  ASSERT_EQ(c.status, 0) << c.err;
  ASSERT_TRUE(fs::exists(dir_ / "cal/calibration.toml"));
  CommandResult r = demix("run c.toml --set 'material.calibration=\"cal/calibration.toml\"' -o run");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(std::ifstream(dir_ / "run/summary.json"));
  EXPECT_EQ(j["status"], "ok");
  EXPECT_NEAR(j["result"]["young_modulus"].get<double>(), 30e9, 0.01 * 30e9);
  EXPECT_NEAR(j["result"]["poisson_ratio"].get<double>(), 0.2, 0.01 * 0.2);
  for (const char* f : {"series.csv", "dem.pvd", "frames/spheres_00000.vtu", "frames/links_00001.vtu", "curves.png"})
    EXPECT_TRUE(fs::exists(dir_ / "run" / f)) << f;
}

TEST_F(Cli, TheFirstCommandGivesTheElasticModuliAFrameAtTheStartAndNoWarning) {
  // The README's first command: sample 3 compressed to failure with the
  // bundled calibration. E and nu come from the elastic part (40 % of the
  // peak), not from the broken sample at the end; the frames start at t = 0.
  CommandResult r = demix("run " DEMIX_SOURCE_DIR "/examples/09-compression-failure/scenario.toml "
                          "--set output.frames=2 --set output.plots=false -o first");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  const auto res = nlohmann::json::parse(std::ifstream(dir_ / "first/summary.json"))["result"];
  // Loose bounds: this test checks where the moduli are fitted, not the
  // calibration (sigma_c is 32.7 MPa against the seed's 33). At 40 % of the
  // peak the sample is still elastic, so E and nu are near the identified
  // 30 GPa and 0.21; fitted at the end, after failure, they were 0.014 GPa and -48.
  EXPECT_LT(res["peak_stress"].get<double>(), -25e6);
  EXPECT_NEAR(res["young_modulus"].get<double>(), 30e9, 0.2 * 30e9);
  EXPECT_NEAR(res["poisson_ratio"].get<double>(), 0.21, 0.06);
  EXPECT_EQ(res["moduli_window"]["up_to_share_of_peak"].get<double>(), 0.4);
  EXPECT_LE(std::abs(res["moduli_window"]["stress"].get<double>()), 0.4 * std::abs(res["peak_stress"].get<double>()));
  std::ifstream pvd(dir_ / "first/dem.pvd");
  const std::string index((std::istreambuf_iterator<char>(pvd)), std::istreambuf_iterator<char>());
  EXPECT_NE(index.find("timestep=\"0\" part=\"0\""), std::string::npos) << index;
  EXPECT_TRUE(fs::exists(dir_ / "first/dem_spheres.pvd"));
  EXPECT_TRUE(fs::exists(dir_ / "first/dem_links.pvd"));
}

TEST_F(Cli, StrengthStageFileCarriesTheTAndXiOfItsC0) {
  // C0 identified in compression belongs to the T and xi it was found
  // with: calibration.toml carries all three, and a run that uses the file
  // gets them in place of its scenario's (summary.json's material says so).
  write("s.toml",
        "[geometry]\nshape = \"box\"\nsize = [0.04, 0.04, 0.08]\ntets_per_edge = 2\n"
        "[material]\ndensity = 2400\nyoung_modulus = 30e9\npoisson_ratio = 0.2\ntensile_strength = 3e6\n"
        "cohesion = 6e6\nfriction_angle = 15\ncontact_friction_angle = 15\nsoftening = 5\n"
        "[loading]\ntest = \"compression\"\ntransits = 10\n"
        "[calibration]\ntolerance = 0.01\ncompressive_strength = 20e6\nstrength_tolerance = 0.05\n"
        "[output]\ndirectory = \"cal\"\nframes = 0\n");
  CommandResult c = demix("calibrate s.toml --set material.softening=8");  // xi given, not identified here
  ASSERT_EQ(c.status, 0) << c.err;
  std::ifstream in(dir_ / "cal/calibration.toml");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string toml = ss.str(), material = toml.substr(0, toml.find("[calibration]"));
  EXPECT_NE(material.find("\ntensile_strength = 3000000 "), std::string::npos) << toml;
  EXPECT_NE(material.find("\nsoftening = 8 "), std::string::npos) << toml;
  const double c0 = nlohmann::json::parse(std::ifstream(dir_ / "cal/summary.json"))["cohesion"].get<double>();
  EXPECT_GT(c0, 6e6);  // 6 MPa gives about 16 MPa here
  CommandResult r = demix("run s.toml --set 'material.calibration=\"cal/calibration.toml\"' --set loading.strain=1e-4 "
                          "--set material.tensile_strength=4e6 -o run");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto m = nlohmann::json::parse(std::ifstream(dir_ / "run/summary.json"))["material"];
  EXPECT_EQ(m["tensile_strength"].get<double>(), 3e6);
  EXPECT_EQ(m["softening"].get<double>(), 8.0);
  EXPECT_EQ(m["cohesion"].get<double>(), c0);
  EXPECT_NEAR(m["friction_angle"].get<double>(), 15.0, 1e-9);
}

TEST_F(Cli, DirectTensionAndSofteningStagesSettleTogether) {
  // T for a direct tensile strength and xi for a fracture energy together:
  // G_f / f_t^2 depends on xi alone, f_t scales with T. The file carries
  // both, each met within its tolerance (tensile_tolerance's default 3 %,
  // and the 10 % given). 25 J/m^2 at 2 MPa is within this small sample's
  // reach; 60 J/m^2 was not: G_f / f_t^2 (J/m^2 per MPa^2) went from 2.0 at
  // xi = 5 to 5.9 at 26 and 9.0 at 95, short of 15, and at xi = 95 the
  // tension no longer separated.
  write("d.toml",
        "[geometry]\nshape = \"box\"\nsize = [0.04, 0.04, 0.08]\ntets_per_edge = 2\n"
        "[material]\ndensity = 2400\nyoung_modulus = 30e9\npoisson_ratio = 0.2\ntensile_strength = 3e6\n"
        "cohesion = 6e6\nfriction_angle = 15\ncontact_friction_angle = 15\nsoftening = 5\n"
        "[loading]\ntest = \"compression\"\ntransits = 10\n"
        "[calibration]\ntolerance = 0.01\ndirect_tensile_strength = 2e6\nfracture_energy = 25\n"
        "fracture_energy_tolerance = 0.1\n"
        "[output]\ndirectory = \"cal\"\nframes = 0\n");
  CommandResult c = demix("calibrate d.toml");
  ASSERT_EQ(c.status, 0) << c.err;
  const auto j = nlohmann::json::parse(std::ifstream(dir_ / "cal/summary.json"));
  EXPECT_NEAR(j["direct_tensile_strength_measured"].get<double>(), 2e6, 0.03 * 2e6);
  EXPECT_NEAR(j["fracture_energy_measured"].get<double>(), 25, 0.1 * 25);
  EXPECT_LT(j["tensile_strength"].get<double>(), 3e6);  // the tension's peak is about T or more
  EXPECT_GT(j["softening"].get<double>(), 5);           // a lower T needs more softening for the same G_f
  std::ifstream in(dir_ / "cal/calibration.toml");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string toml = ss.str();
  EXPECT_NE(toml.find("[direct_tension]"), std::string::npos) << toml;
  EXPECT_NE(toml.find("[fracture_energy]"), std::string::npos) << toml;
  const std::size_t t = toml.find("\ntensile_strength = ");
  ASSERT_NE(t, std::string::npos) << toml;
  const std::string line = toml.substr(t + 1, toml.find('\n', t + 1) - t - 1);
  EXPECT_NE(line.find("# identified"), std::string::npos) << line;
  EXPECT_NEAR(std::stod(line.substr(line.find('=') + 1)), j["tensile_strength"].get<double>(), 1e-6 * 2e6);
}

TEST_F(Cli, UnstableRunStopsAndKeepsItsGoodOutput) {
  // dem.time_step above the critical step is refused before the run (below);
  // an absurd imposed velocity still overflows the state as it runs.
  write("u.toml",
        "[geometry]\nshape = \"box\"\nsize = [0.04, 0.04, 0.08]\ntets_per_edge = 2\n"
        "[material]\ndensity = 2400\nyoung_modulus = 30e9\npoisson_ratio = 0.2\nalpha = 4\nbeta = 3\ngamma = 3\n"
        "[loading]\ntest = \"zones\"\nduration = 1e-4\n"
        "[[loading.zone]]\nname = \"bottom\"\nface = \"zmin\"\nthickness = 0.01\n"
        "[[loading.zone]]\nname = \"top\"\nface = \"zmax\"\nthickness = 0.01\nvelocity = [0, 0, 1e150]\n"
        "[output]\ndirectory = \"u\"\nplots = false\n");
  CommandResult r = demix("run u.toml");
  EXPECT_EQ(r.status, 4) << r.err;
  EXPECT_NE(r.err.find("went unstable at step"), std::string::npos) << r.err;
  auto j = nlohmann::json::parse(std::ifstream(dir_ / "u/summary.json"));
  EXPECT_EQ(j["status"], "unstable");
  EXPECT_TRUE(fs::exists(dir_ / "u/series.csv"));
  CommandResult big = demix("run u.toml --set dem.time_step=2e-6 -o big");
  EXPECT_EQ(big.status, 2) << big.err;
  EXPECT_NE(big.err.find("dem.time_step = 2e-06 s is above the critical step of a DE's"), std::string::npos) << big.err;
}

TEST_F(Cli, RunNamesMissingOrBadKeys) {
  const std::string base = "[geometry]\nshape = \"box\"\nsize = [0.04, 0.04, 0.08]\ntets_per_edge = 2\n";
  struct Case {
    std::string extra, expected;
  };
  const std::vector<Case> cases = {
      {"[material]\nyoung_modulus = 30e9\npoisson_ratio = 0.2\nalpha = 4\nbeta = 3\ngamma = 3\n[loading]\ntest = \"compression\"\n",
       "key 'material.density' is required"},
      {"[material]\ndensity = 2400\nyoung_modulus = 30e9\npoisson_ratio = 0.2\n[loading]\ntest = \"compression\"\n",
       "key 'material.alpha' is required"},
      {"[material]\ndensity = 2400\nyoung_modulus = 30e9\npoisson_ratio = 0.2\nalpha = 4\nbeta = -9\ngamma = 1\n"
       "[loading]\ntest = \"compression\"\n",
       "non-positive normal stiffness"},
      {"[material]\ndensity = 2400\nyoung_modulus = 30e9\npoisson_ratio = 0.7\n", "key 'material.poisson_ratio'"},
      {"[material]\ndensity = -1\n", "key 'material.density'"},
      {"[material]\ndensity = 2400\nyoung_modulus = 30e9\npoisson_ratio = 0.2\nalpha = 4\nbeta = 3\ngamma = 3\n"
       "[loading]\ntest = \"compression\"\nzone_thickness = 1e-6\n",
       "selects no DE"},
      // The concrete law's keys (docs/fracture.md).
      {"[material]\ntensile_strength = 3e6\ncohesion = 6e6\nfriction_angle = 90\ncontact_friction_angle = 15\n"
       "softening = 5\n",
       "key 'material.friction_angle': expected a value in [0, 90)"},
      {"[material]\ntensile_strength = -3e6\ncohesion = 6e6\nfriction_angle = 15\ncontact_friction_angle = 15\n"
       "softening = 5\n",
       "key 'material.tensile_strength'"},
      {"[material]\ntensile_strength = 3e6\ncohesion = 6e6\nfriction_angle = 15\ncontact_friction_angle = 15\n"
       "softening = 0\n",
       "key 'material.softening': expected a value in (0, inf]"},
      {"[material]\ntensile_strength = 3e6\ncohesion = 6e6\n", "key 'material.friction_angle': fracture needs all of"},
      {"[material]\ndensity = 2400\nyoung_modulus = 30e9\npoisson_ratio = 0.2\nalpha = 4\nbeta = 3\ngamma = 3\n"
       "[loading]\ntest = \"zones\"\nduration = 1e-4\n[[loading.platen]]\nname = \"top\"\npoint = [0, 0, 0.5]\n"
       "normal = [0, 0, -1]\ntouch = false\n",
       "loading.platen 'top' touches no DE"},
  };
  for (const auto& c : cases) {
    write("bad.toml", base + c.extra + "[output]\ndirectory = \"out\"\n");
    CommandResult r = demix("run bad.toml");
    EXPECT_EQ(r.status, 2) << c.extra << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << c.extra;
  }
}

TEST_F(Cli, ZonesFromFacesAndMeshGroups) {
  // A small column with alpha, beta, gamma of the order calibrate finds.
  const std::string column = "[geometry]\nshape = \"box\"\nsize = [0.04, 0.04, 0.08]\ntets_per_edge = 2\n"
        "[material]\ndensity = 2400\nyoung_modulus = 30e9\npoisson_ratio = 0.2\nalpha = 3.8\nbeta = 2.8\ngamma = 2.8\n"
        "[loading]\ntest = \"zones\"\nduration = 1e-4\n";
  write("z.toml",
        column +
        "[[loading.zone]]\nname = \"base\"\ngroup = \"zmin\"\nthickness = 0.005\n"
        "[[loading.zone]]\nname = \"head\"\nface = \"zmax\"\nthickness = 0.005\ndisplacement = [0, 0, -1e-5]\n"
        "components = \"z\"\nramp = 8e-5\n[output]\ndirectory = \"z\"\nframes = 0\n"
        "[[output.probe]]\nname = \"top\"\nwithin = [[-1, -1, 0.07], [1, 1, 1]]\n"
        "[[output.probe]]\nname = \"middle\"\nwithin = [[-1, -1, 0.035], [1, 1, 0.045]]\n");
  CommandResult r = demix("run z.toml");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(std::ifstream(dir_ / "z/summary.json"));
  // The probes: the DEs near the head went down with it (1e-5 m; within 30
  // %, as the probe's slab reaches 10 mm below the zone), those at
  // mid-height about half as far (a column in uniform compression; +-0.15
  // for the free ends' Poisson bulge and the ramp's end).
  ASSERT_EQ(j["result"]["probes"].size(), 2u);
  EXPECT_GT(j["result"]["probes"][0]["particles"].get<int>(), 10);
  const auto u = demix::test_support::csvColumns(dir_ / "z/series.csv", {"top_uz", "middle_uz"});
  EXPECT_NEAR(u[0].back(), -1e-5, 0.3e-5);
  EXPECT_NEAR(u[1].back() / u[0].back(), 0.5, 0.15);
  const auto& zones = j["result"]["zones"];
  ASSERT_EQ(zones.size(), 2u);
  // The base holds the column up, the head pushes it down: opposite axial forces.
  EXPECT_GT(zones[0]["reaction"][2].get<double>(), 0);
  EXPECT_LT(zones[1]["reaction"][2].get<double>(), 0);
  // Energy balance: the work of the zones is what the sample holds.
  const double work = j["result"]["work"], stored = j["result"]["elastic_energy"].get<double>() +
                                                     j["result"]["kinetic_energy"].get<double>();
  EXPECT_NEAR(stored, work, 0.02 * work);
  // A zone key that does not exist, and a zone that selects nothing.
  write("bad.toml", column + "[[loading.zone]]\nname = \"head\"\nface = \"zmax\"\nthickness = 0.005\nspeed = 3\n");
  r = demix("run bad.toml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("key 'loading.zone[1].speed'"), std::string::npos) << r.err;
  write("bad.toml", column + "[[loading.zone]]\nname = \"pin\"\ngroup = \"no_such_group\"\nthickness = 0.005\n");
  r = demix("run bad.toml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no physical group 'no_such_group'"), std::string::npos) << r.err;
  // A probe without a box, one whose name is a zone's, one in no DE.
  const std::string zone = "[[loading.zone]]\nname = \"base\"\nface = \"zmin\"\nthickness = 0.005\n";
  write("bad.toml", column + zone + "[[output.probe]]\nname = \"p\"\n");
  EXPECT_NE(demix("run bad.toml").err.find("key 'output.probe[1].within': give the box"), std::string::npos);
  write("bad.toml", column + zone + "[[output.probe]]\nname = \"base\"\nwithin = [[0, 0, 0], [1, 1, 1]]\n");
  EXPECT_NE(demix("run bad.toml").err.find("the name 'base' is used twice"), std::string::npos);
  write("bad.toml", column + zone + "[[output.probe]]\nname = \"p\"\nwithin = [[5, 5, 5], [6, 6, 6]]\n");
  r = demix("run bad.toml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("output.probe 'p': no DE has its centre in its box"), std::string::npos) << r.err;
}

TEST_F(Cli, BrazilianWithFeStripsRunsInOneLoop) {
  // The bundled FE-strip Brazilian scenario at CI size, for its first 3 ms
  // (the elastic rise): the held bottom strip and the pushed top strip both
  // carry the load, the press does positive work, and one ParaView index
  // holds spheres, links and FE parts. The DEs of tets_per_edge = 3 (about
  // 3,000): on a mesh of 0.05 m the top strip bounces off a ridge of the
  // packing and the bottom one carries nothing until 4 ms.
  const std::string scenario = DEMIX_SOURCE_DIR "/examples/08-brazilian-test/fe-strips.toml";
  CommandResult r = demix("run '" + scenario +
                          "' --set geometry.element_size=0.04 --set packing.rmin=0.004044 --set packing.rmax=0.01213 "
                          "--set loading.duration=3e-3 --set output.frames=2 "
                          "--set material.alpha=3.79 --set material.beta=2.77 --set material.gamma=2.77 -o out");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("time step"), std::string::npos) << r.err;
  auto j = nlohmann::json::parse(std::ifstream(dir_ / "out/summary.json"));
  const auto& res = j["result"];
  EXPECT_GT(res["fe_elements"].get<int>(), 100);
  const auto& d = res["fe_drives"];
  ASSERT_EQ(d.size(), 2u);
  // [N]: 0.1 mm of press travel on a cylinder of about 1 GN/m already gives kN.
  EXPECT_GT(d[0]["peak_force"].get<double>(), 500.0);
  EXPECT_GT(d[1]["peak_force"].get<double>(), 500.0);
  EXPECT_GT(res["work"].get<double>(), 0.0);
  std::ifstream pvd(dir_ / "out/dem.pvd");
  std::stringstream text;
  text << pvd.rdbuf();
  EXPECT_NE(text.str().find("frames/fe_00001.vtu"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "out/frames/fe_00001.vtu"));
}

TEST_F(Cli, BrazilianStageIdentifiesT) {
  // The Brazilian stage of `demix calibrate` on a coarse, short cylinder
  // between rigid platens (about 500 DEs, 8 ms): from T = 2.3 MPa, secant
  // steps on T reach the target sigma_t within the 3 % tolerance, C0 / T is
  // kept, and a run with the written calibration finds the same P.
  write("cal.toml", "[material]\nalpha = 3.79\nbeta = 2.77\ngamma = 2.77\n");
  write("b.toml",
        "[geometry]\nshape = \"cylinder\"\ndiameter = 0.16\nlength = 0.04\nelement_size = 0.08\n"
        "[material]\ndensity = 2400\nyoung_modulus = 25e9\npoisson_ratio = 0.16\ncalibration = \"cal.toml\"\n"
        "tensile_strength = 2.3e6\ncohesion = 4.5e6\nfriction_angle = 15\ncontact_friction_angle = 15\nsoftening = 5\n"
        "[loading]\ntest = \"zones\"\nduration = 8e-3\n"
        "[[loading.platen]]\nname = \"top\"\npoint = [0, 0.08, 0]\nnormal = [0, -1, 0]\nvelocity = [0, -0.1, 0]\n"
        "ramp = 5e-4\n"
        "[[loading.platen]]\nname = \"bottom\"\npoint = [0, -0.08, 0]\nnormal = [0, 1, 0]\nvelocity = [0, 0.1, 0]\n"
        "ramp = 5e-4\n"
        "[calibration]\ntensile_strength = 0.5e6\npress = \"top\"\n"
        "[output]\ndirectory = \"t\"\nplots = false\nframes = 0\n");
  CommandResult wrong = demix("calibrate b.toml --set 'calibration.press=\"middle\"'");
  EXPECT_NE(wrong.status, 0);
  EXPECT_NE(wrong.err.find("key 'calibration.press': no [[loading.platen]] or [[fem.drive]] is named \"middle\""),
            std::string::npos)
      << wrong.err;
  CommandResult c = demix("calibrate b.toml");
  ASSERT_EQ(c.status, 0) << c.err;
  auto j = nlohmann::json::parse(std::ifstream(dir_ / "t/summary.json"));
  const double t = j["tensile_strength"].get<double>(), c0 = j["cohesion"].get<double>();
  EXPECT_NEAR(j["splitting_strength_measured"].get<double>(), 0.5e6, 0.03 * 0.5e6);
  EXPECT_LT(t, 2.3e6);  // 2.3 MPa gives about 0.8 MPa here
  EXPECT_NEAR(c0 / t, 4.5 / 2.3, 1e-9);
  EXPECT_GE(j["tests"].size(), 2u);
  CommandResult r = demix("run b.toml --set 'material.calibration=\"t/calibration.toml\"' -o run");
  ASSERT_EQ(r.status, 0) << r.err;
  // P: the peak over the samples of the mean force on the two platens, as
  // series.csv has them. The same deterministic run: the same P, to the
  // CSV's 9 digits.
  std::ifstream csv(dir_ / "run/series.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "time,kinetic_energy,elastic_energy,work,fracture_energy,friction_energy,platens_energy,top_fx,top_fy,"
                  "top_fz,bottom_fx,bottom_fy,bottom_fz");
  double p = 0;
  while (std::getline(csv, line)) {
    std::vector<double> v;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 13u);
    p = std::max(p, 0.5 * (std::hypot(v[7], v[8], v[9]) + std::hypot(v[10], v[11], v[12])));
  }
  const double measured = j["splitting_strength_measured"].get<double>();
  EXPECT_NEAR(2 * p / (3.141592653589793 * 0.16 * 0.04), measured, 1e-7 * measured);

  // The fragment tables: every DE in one fragment of fragments.csv, and in
  // core_fragments.csv or peeled off the core; the largest rows first.
  auto runSummary = nlohmann::json::parse(std::ifstream(dir_ / "run/summary.json"))["result"];
  for (const char* table : {"fragments.csv", "core_fragments.csv"}) {
    std::ifstream f(dir_ / "run" / table);
    ASSERT_TRUE(std::getline(f, line)) << table;
    EXPECT_EQ(line, "fragment,particles,mass,x,y,z");
    std::size_t des = 0, rows = 0, previous = SIZE_MAX;
    while (std::getline(f, line)) {
      const std::size_t size = std::stoul(line.substr(line.find(',') + 1));
      EXPECT_LE(size, previous);
      previous = size, des += size, ++rows;
    }
    const bool core = std::string(table) == "core_fragments.csv";
    EXPECT_EQ(rows, runSummary[core ? "core_fragments" : "fragments"].get<std::size_t>()) << table;
    EXPECT_EQ(des + (core ? runSummary["peeled_off_core"].get<std::size_t>() : 0),
              runSummary["particles"].get<std::size_t>())
        << table;
  }

  // The press stops at failure: the same run ends once the top platen's
  // force stayed below 10 % of its peak, with the same P, in fewer steps.
  CommandResult s = demix("run b.toml --set 'material.calibration=\"t/calibration.toml\"' -o stop "
                          "--set loading.stop_after_peak=0.1 --set 'loading.stop_force=\"top\"'");
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_NE(s.err.find("top fell below loading.stop_after_peak of its peak"), std::string::npos) << s.err;
  auto full = nlohmann::json::parse(std::ifstream(dir_ / "run/summary.json"))["result"];
  auto stop = nlohmann::json::parse(std::ifstream(dir_ / "stop/summary.json"))["result"];
  EXPECT_FALSE(full["stopped_after_peak"].get<bool>());
  EXPECT_TRUE(stop["stopped_after_peak"].get<bool>());
  EXPECT_LT(stop["steps"].get<long>(), full["steps"].get<long>());
  EXPECT_DOUBLE_EQ(stop["platens"][0]["peak_normal_force"].get<double>(),
                   full["platens"][0]["peak_normal_force"].get<double>());
  const auto end = stop["platens"][0]["reaction"];
  EXPECT_LT(std::hypot(end[0].get<double>(), end[1].get<double>(), end[2].get<double>()),
            0.1 * stop["platens"][0]["peak_normal_force"].get<double>());
  // Not armed: a force that never passes stop_above never stops the run.
  CommandResult n = demix("run b.toml --set 'material.calibration=\"t/calibration.toml\"' -o never --set output.frames=0 "
                          "--set loading.stop_after_peak=0.1 --set 'loading.stop_force=\"top\"' --set loading.stop_above=1e9");
  ASSERT_EQ(n.status, 0) << n.err;
  auto never = nlohmann::json::parse(std::ifstream(dir_ / "never/summary.json"))["result"];
  EXPECT_FALSE(never["stopped_after_peak"].get<bool>());
  EXPECT_EQ(never["steps"].get<long>(), full["steps"].get<long>());
}

TEST_F(Cli, NotchedStageIdentifiesXi) {
  // The notched stage of `demix calibrate`: a coarse Nooru-Mohamed plate
  // (Rmax 9 mm, about 2,700 DEs) pulled apart in pure tension, xi adjusted
  // from the seed's 5 until G_F over the ligament is within 5 % of the
  // target; a run with the written calibration dissipates the same energy.
  // (The target is half the plate concrete's 110 J/m^2, which needs an xi
  // whose cracks open further than this short pull.)
  write("cal.toml", "[material]\nalpha = 3.79\nbeta = 2.77\ngamma = 2.77\n");
  write("n.toml",
        "[geometry]\nshape = \"notched_plate\"\nelement_size = 0.035\n[packing]\nrmin = 0.003\nrmax = 0.009\n"
        "[material]\ndensity = 2400\nyoung_modulus = 29e9\npoisson_ratio = 0.2\ncalibration = \"cal.toml\"\n"
        "tensile_strength = 3e6\ncohesion = 6e6\nfriction_angle = 15\ncontact_friction_angle = 15\nsoftening = 5\n"
        "[loading]\ntest = \"zones\"\nduration = 9.8e-3\n"
        "[[loading.zone]]\nname = \"bottom\"\nface = \"ymin\"\nthickness = 0.018\n"
        "[[loading.zone]]\nname = \"top\"\nface = \"ymax\"\nthickness = 0.018\ndisplacement = [0, 8e-4, 0]\n"
        "components = \"y\"\nramp = 9.8e-3\n"
        "[calibration]\nfracture_energy = 55\ncrack_area = 7.5e-3\npull = \"top\"\n"
        "[output]\ndirectory = \"t\"\nplots = false\nframes = 0\n");
  CommandResult c = demix("calibrate n.toml");
  ASSERT_EQ(c.status, 0) << c.err;
  auto j = nlohmann::json::parse(std::ifstream(dir_ / "t/summary.json"));
  EXPECT_EQ(j["stage"], "notched");
  EXPECT_NEAR(j["fracture_energy_measured"].get<double>(), 55, 0.05 * 55);
  EXPECT_GT(j["softening"].get<double>(), 5);  // xi = 5 gives about 30 J/m^2 here
  EXPECT_GE(j["tests"].size(), 2u);
  CommandResult r = demix("run n.toml --set 'material.calibration=\"t/calibration.toml\"' -o run");
  ASSERT_EQ(r.status, 0) << r.err;
  auto run = nlohmann::json::parse(std::ifstream(dir_ / "run/summary.json"));
  double top = 0, peak = 0;
  for (const auto& z : run["result"]["zones"])
    if (z["name"] == "top") top = std::abs(z["reaction"][1].get<double>()), peak = z["peak_reaction"].get<double>();
  EXPECT_LT(top, 0.05 * peak);  // apart
  const auto& e = run["result"];
  const double g = (e["work"].get<double>() - e["elastic_energy"].get<double>() - e["kinetic_energy"].get<double>()) / 7.5e-3;
  EXPECT_NEAR(g, j["fracture_energy_measured"].get<double>(), 1e-6 * g);  // the same deterministic run
  // An unloading the run cannot reach: the message says what to change.
  CommandResult shortPull = demix("calibrate n.toml --set loading.duration=1e-3 -o s");
  EXPECT_NE(shortPull.status, 0);
  EXPECT_NE(shortPull.err.find("n.toml: the notched sample did not come apart"), std::string::npos) << shortPull.err;
  EXPECT_FALSE(fs::exists(dir_ / "s"));
}

TEST_F(Cli, NooruMohamedWithTheSeedsCohesionFailsInShear) {
  // Why case 3 identifies C0 (docs/fracture.md): with xi raised for the
  // fracture energy (27, as on the notched plate) and the seed's C0 = 6 MPa,
  // the ligament gives way by links broken in shear, which do not soften;
  // with C0 = 12 MPa, as the concrete's compressive strength asks, the same
  // plate holds the same shear force with no link broken in shear. Phase 1
  // alone (Ps = 35 kN, the top free), on the coarse plate of the test below
  // (about 2,700 DEs), where the seed's C0 fails at 35 kN with 58 % of the
  // broken links broken in shear and C0 = 12 MPa holds it with 14 links
  // broken, none in shear.
  std::ifstream in(DEMIX_SOURCE_DIR "/examples/10-nooru-mohamed/scenario.toml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("force = [5e3, 0, 0]", "force = [35e3, 0, 0]");
  replace("force_until = 1.5e-3", "force_until = 3e-3");  // the top free throughout
  replace("start = 1.5e-3", "start = 3e-3");
  write("phase1.toml", text);
  struct Outcome {
    double shearShare, travel;
    long fragments;
  };
  auto run = [&](const std::string& cohesion) -> Outcome {
    const std::string out = "out-" + cohesion;
    CommandResult r = demix("run phase1.toml --set loading.duration=3e-3 --set packing.rmin=0.003 "
                            "--set packing.rmax=0.009 --set geometry.element_size=0.035 --set material.alpha=3.79 "
                            "--set material.beta=2.77 --set material.gamma=2.77 --set material.softening=27 "
                            "--set material.cohesion=" + cohesion + " --set output.frames=0 -o " + out);
    EXPECT_EQ(r.status, 0) << r.err;
    auto j = nlohmann::json::parse(std::ifstream(dir_ / out / "summary.json"))["result"];
    double travel = 0;
    for (const auto& z : j["zones"])
      if (z["name"] == "left_upper") travel = std::abs(z["force_travel"][0].get<double>());
    const double broken = j["broken_links"].get<double>();
    return {broken > 0 ? j["broken_in_shear"].get<double>() / broken : 0.0, travel, j["fragments"].get<long>()};
  };
  const Outcome seed = run("6e6"), identified = run("12e6");
  EXPECT_GT(seed.shearShare, 0.4);
  EXPECT_GE(seed.travel, 2.5e-4 * (1 - 1e-9));  // at its end stops: the plate gave way
  EXPECT_GT(seed.fragments, 1);
  EXPECT_LT(identified.shearShare, 0.05);
  EXPECT_LT(identified.travel, 2e-4);  // held, as run.sh's criterion asks
  EXPECT_EQ(identified.fragments, 1);
}

TEST_F(Cli, NooruMohamedCracksStartAtBothNotches) {
  // Validation case 3 at CI size: the bundled path 4a (Ps = 5 kN, then the
  // top pulled up 0.15 mm) on a coarse packing (Rmax 9 mm, about 2,700 DEs).
  // The shear force is carried through phase 1 (the seed's plate holds up
  // to 27.5 kN) with the top free, and the damage grows from both notch tips
  // (y = 100 mm, x = 25 and 175 mm), as in the seed's Figs. 14 and 16:
  // scripts/crack_paths.py, following the damage from each tip, finds a band
  // there before the plate falls apart. Once it does, the shear zone stops at
  // its end stops (0.25 mm) instead of flying off.
  const std::string scenario = DEMIX_SOURCE_DIR "/examples/10-nooru-mohamed/scenario.toml";
  CommandResult r = demix("run '" + scenario +
                          "' --set packing.rmin=0.003 --set packing.rmax=0.009 --set geometry.element_size=0.035 "
                          "--set material.alpha=3.79 --set material.beta=2.77 --set material.gamma=2.77 "
                          "--set output.frames=3 -o out");
  ASSERT_EQ(r.status, 0) << r.err;
  // Ps and the normal force at the end of phase 1 (1.3 to 1.5 ms), from series.csv.
  std::ifstream csv(dir_ / "out/series.csv");
  std::string line, name;
  std::getline(csv, line);
  std::istringstream head(line);
  int shear = -1, normal = -1;
  for (int k = 0; std::getline(head, name, ','); ++k) {
    if (name == "left_upper_fx") shear = k;
    if (name == "top_fy") normal = k;
  }
  ASSERT_TRUE(shear >= 0 && normal >= 0) << "series.csv lacks left_upper_fx or top_fy";
  double ps = 0, pt = 0;
  int n = 0;
  while (std::getline(csv, line)) {
    std::vector<double> v;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) v.push_back(std::stod(cell));
    if (v[0] >= 1.3e-3 && v[0] <= 1.5e-3) ps += v[shear], pt += v[normal], ++n;
  }
  ASSERT_GT(n, 0);
  EXPECT_NEAR(ps / n, 5e3, 0.02 * 5e3);
  EXPECT_NEAR(pt / n, 0.0, 0.02 * 5e3);  // the top is free in phase 1: no normal force
  auto j = nlohmann::json::parse(std::ifstream(dir_ / "out/summary.json"));
  for (const auto& z : j["result"]["zones"])
    if (z["name"] == "left_upper") EXPECT_LE(std::abs(z["force_travel"][0].get<double>()), 2.5e-4 * (1 + 1e-9));
  const std::string script = DEMIX_SOURCE_DIR "/scripts/crack_paths.py";
  ASSERT_EQ(std::system(("cd '" + dir_.string() + "' && /usr/bin/python3 '" + script + "' out > cracks.txt").c_str()), 0);
  auto c = nlohmann::json::parse(std::ifstream(dir_ / "out/cracks.json"));
  EXPECT_GE(c["largest_fragment_share"].get<double>(), 0.95);
  for (const char* side : {"left_crack", "right_crack"}) {
    const auto& path = c[side];
    ASSERT_GE(path.size(), 2u) << side << ": no damage band from the notch tip";
    EXPECT_NEAR(path[0][1].get<double>(), 0.1, 0.015) << side;  // y of the first 10 mm column past the tip
  }
}

TEST_F(Cli, TheDeclaredKeysInTheDocsAreCurrent) {
  // docs/scenario.md carries `demix keys SECTION --alone` between one pair of
  // markers per section: regenerate them with scripts/update-key-docs.py
  // when a declaration changes.
  std::ifstream in(std::string(DEMIX_SOURCE_DIR) + "/docs/scenario.md");
  std::stringstream doc;
  doc << in.rdbuf();
  const std::string text = doc.str();
  std::set<std::string> documented;
  for (std::size_t at = text.find("<!-- demix keys "); at != std::string::npos; at = text.find("<!-- demix keys ", at + 1)) {
    const std::size_t colon = text.find(": begin -->\n", at);
    if (colon == std::string::npos || text.compare(at, 16, "<!-- demix keys ") != 0) continue;
    const std::string section = text.substr(at + 16, colon - at - 16);
    if (section.find(' ') != std::string::npos) continue;  // an end marker
    const std::string begin = "<!-- demix keys " + section + ": begin -->\n",
                      end = "<!-- demix keys " + section + ": end -->";
    const std::size_t b = text.find(end, at);
    ASSERT_NE(b, std::string::npos) << section;
    EXPECT_TRUE(documented.insert(section).second) << section << " has two tables";
    const CommandResult r = demix("keys " + section + " --alone");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(text.substr(at + begin.size(), b - at - begin.size()), read("stdout.txt")) << section;
  }
  for (const ScenarioKey* k : scenarioKeys()) {
    const std::string section = k->section().empty() ? "top" : k->section();
    EXPECT_TRUE(documented.count(section)) << "docs/scenario.md has no table of [" << section << "]";
  }
  EXPECT_NE(demix("keys nope").err.find("no key is declared in [nope]"), std::string::npos);
  ASSERT_EQ(demix("keys loading").status, 0);
  EXPECT_NE(read("stdout.txt").find("**[[loading.zone]]**"), std::string::npos);  // and the sections under it
}
