// demix calibrate: alpha, beta, gamma of Eq. (1) for the scenario's E and nu.
#include <fmt/core.h>
#include <fmt/os.h>

#include <numbers>
#include <optional>

#include "commands.hpp"
#include "common.hpp"
#include "demix/calibration/elastic_calibration.hpp"
#include "demix/calibration/strength_calibration.hpp"
#include "demix/core/error.hpp"
#include "demix/io/output_dir.hpp"
#include "demix/io/summary.hpp"

namespace demix::cli {

int calibrate(const CommonArgs& args) {
  Scenario s = loadScenario(args.scenario, args.overrides);
  if (!s.material.youngModulus || !s.material.poissonRatio)
    throw InputError(s.path + ": keys 'material.young_modulus' and 'material.poisson_ratio' are the calibration targets");
  DemControls controls = demControls(s);
  controls.frames = 0;
  const DemControls withFracture = controls;
  controls.fracture.reset();  // the elastic stage stays elastic
  Scenario forTest = s;
  if (forTest.loading.test.empty()) forTest.loading.test = "compression";
  if (forTest.loading.test == "shear")
    throw InputError(s.path + ": key 'loading.test': the calibration needs a uniaxial test (compression or tension)");
  LabTestSpec spec = labTestSpec(forTest);
  ElasticTargets targets;
  targets.youngModulus = *s.material.youngModulus;
  targets.poissonRatio = *s.material.poissonRatio;
  targets.tolerance = s.calibration.tolerance;
  targets.maxIterations = s.calibration.maxIterations;

  OutputDir out(args.output.empty() ? s.output.directory : args.output);
  TetMesh mesh;
  nlohmann::json info;
  Assembly a = obtainAssembly(s, mesh, info);

  auto csv = fmt::output_file(out.file("calibration.csv").string());
  csv.print("iteration,shear_ratio,scale,alpha,beta,gamma,young_modulus,poisson_ratio,kinetic_to_elastic,steps\n");
  int iteration = 0;
  nlohmann::json history = nlohmann::json::array();
  auto onStep = [&](const CalibrationStep& st) {
    ++iteration;
    const auto& p = st.params;
    fmt::print(stderr, "demix: test {}: K_S/K_N = {:.4f} (alpha {:.4f}, beta = gamma {:.4f}) -> E = {:.4g} Pa, nu = {:.4f}\n",
               iteration, st.shearRatio, p.alpha, p.beta, st.test.youngModulus, st.test.poissonRatio);
    csv.print("{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.3g},{}\n", iteration, st.shearRatio, st.scale,
              p.alpha, p.beta, p.gamma, st.test.youngModulus, st.test.poissonRatio, st.test.kineticToElastic,
              st.test.steps);
    history.push_back({{"shear_ratio", st.shearRatio}, {"alpha", p.alpha}, {"beta", p.beta}, {"gamma", p.gamma},
                       {"young_modulus", st.test.youngModulus}, {"poisson_ratio", st.test.poissonRatio}});
  };
  ElasticCalibration c = calibrateElastic(a, targets, spec, controls, onStep);
  csv.close();
  if (!c.converged)
    throw InputError(fmt::format("{}: the calibration did not reach E = {:.4g} Pa, nu = {:.4f} within {} in {} tests "
                                 "(last: E = {:.4g}, nu = {:.4f}); no calibration written. A Poisson ratio above about "
                                 "0.25 is out of reach of normal + shear links; a larger interaction_range helps",
                                 s.path, targets.youngModulus, targets.poissonRatio, targets.tolerance,
                                 c.history.size(), c.youngModulus, c.poissonRatio));
  // Strength stage: C0 for the target compressive strength, xi as given.
  std::optional<StrengthCalibration> strength;
  if (s.calibration.compressiveStrength > 0) {
    LabTestSpec comp = spec;
    comp.strain = -s.calibration.strengthStrain;
    comp.transits = s.calibration.strengthTransits;
    comp.stopAfterPeak = 0.7;
    strength = calibrateCohesion(a, c.params, comp, withFracture, s.calibration.compressiveStrength,
                                 s.calibration.strengthTolerance, s.calibration.maxIterations,
                                 [&](const StrengthStep& st) {
                                   fmt::print(stderr, "demix: compression with C0 = {:.4g} Pa -> sigma_c = {:.4g} Pa ({} steps)\n",
                                              st.cohesion, st.peakStress, st.steps);
                                 });
    if (strength->saturated)
      throw InputError(fmt::format("{}: sigma_c stops at {:.4g} Pa whatever C0 (last {:.4g} Pa): the failure is governed by "
                                   "the tensile strength; raise material.tensile_strength to reach {:.4g} Pa. No "
                                   "calibration written",
                                   s.path, strength->compressiveStrength, strength->cohesion,
                                   s.calibration.compressiveStrength));
    if (!strength->converged)
      throw InputError(fmt::format("{}: C0 did not reach sigma_c = {:.4g} Pa within {} (last: C0 = {:.4g} Pa gave "
                                   "{:.4g} Pa); no calibration written",
                                   s.path, s.calibration.compressiveStrength, s.calibration.strengthTolerance,
                                   strength->cohesion, strength->compressiveStrength));
  }
  auto toml = fmt::output_file(out.file("calibration.toml").string());
  toml.print("# demix calibration of Eq. (1) for this packing: use it with\n"
             "#   [material]\n#   calibration = \"calibration.toml\"\n"
             "# alpha, beta, gamma belong to the packing generator, its settings and\n"
             "# the interaction range; E and nu come from the scenario that uses them.\n"
             "[material]\nalpha = {}\nbeta = {}\ngamma = {}\n{}\n"
             "[calibration]\nscenario = \"{}\"\nyoung_modulus_target = {}\npoisson_ratio_target = {}\n"
             "young_modulus_measured = {}\npoisson_ratio_measured = {}\ninteraction_range = {}\n"
             "particles = {}\nlinks = {}\ntests = {}\n",
             c.params.alpha, c.params.beta, c.params.gamma,
             strength ? fmt::format("cohesion = {}  # identified: replaces the scenario's\n", strength->cohesion) : "",
             args.scenario, targets.youngModulus,
             targets.poissonRatio, c.youngModulus, c.poissonRatio, s.interactionRange, a.size(),
             c.history.back().test.links, c.history.size());
  if (strength)
    toml.print("\n# C0 identified for the compressive strength below (with T, Phi_i, xi of the scenario);\n"
               "# it replaces material.cohesion of the scenarios that use this file.\n"
               "[strength]\ncompressive_strength_target = {}\ncompressive_strength_measured = {}\n"
               "tensile_strength = {}\nfriction_angle_deg = {}\nsoftening = {}\n",
               s.calibration.compressiveStrength, strength->compressiveStrength, *s.material.tensileStrength,
               *s.material.frictionAngle * 180 / std::numbers::pi, *s.material.softening);
  toml.close();
  nlohmann::json j = {{"command", "calibrate"},
                      {"demix_version", DEMIX_VERSION},
                      {"scenario", args.scenario},
                      {"title", s.title},
                      {"alpha", c.params.alpha},
                      {"beta", c.params.beta},
                      {"gamma", c.params.gamma},
                      {"young_modulus_target", targets.youngModulus},
                      {"poisson_ratio_target", targets.poissonRatio},
                      {"young_modulus_measured", c.youngModulus},
                      {"poisson_ratio_measured", c.poissonRatio},
                      {"tests", history},
                      {"cohesion", strength ? nlohmann::json(strength->cohesion) : nlohmann::json(nullptr)},
                      {"compressive_strength_measured",
                       strength ? nlohmann::json(strength->compressiveStrength) : nlohmann::json(nullptr)},
                      {"files", {"calibration.toml", "calibration.csv"}}};
  j.update(info);
  writeJson(j, out.file("summary.json").string());
  out.commit();
  fmt::print(stderr, "demix: alpha = {:.6g}, beta = gamma = {:.6g}; E = {:.4g} Pa, nu = {:.4f}\ndemix: results in {}/\n",
             c.params.alpha, c.params.beta, c.youngModulus, c.poissonRatio, out.finalPath().string());
  return 0;
}

}  // namespace demix::cli
