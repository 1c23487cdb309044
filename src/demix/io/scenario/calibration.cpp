// [calibration]
#include "demix/io/scenario/reader.hpp"

namespace demix::scenario_input {

namespace {
const ScenarioKey kKeys[] = {
    {"calibration.tolerance", "[-]", 0.005, {0, 0.5, true}, "relative tolerance on E and nu"},
    {"calibration.max_iterations", "[-]", 12, {1, 100}, "virtual tests at most (per stage)", KeyType::Integer},
    {"calibration.compressive_strength", "[Pa]", 0, {0, kInf},
     "target sigma_c of the strength stage: identify C0 (needs the concrete law; `cohesion` is the first guess); "
     "0: no strength stage"},
    {"calibration.strength_tolerance", "[-]", 0.02, {0, 0.5, true}, "relative, on sigma_c"},
    {"calibration.strength_strain", "[-]", 5e-3, {0, 0.1, true},
     "the strength stage's compression goes at most to this strain (it stops at 70 % of the peak, after it)"},
    {"calibration.strength_transits", "[-]", 60, {1, 1e5}, "its ramp, in P-wave transits"},
    {"calibration.fracture_energy", "[J/m^2]", 0, {0, kInf},
     "target G_f of the softening stage: identify xi in direct tension to separation (needs the concrete law; "
     "`softening` is the first guess); 0: none. It runs before the strength stage. On a `loading.test = \"zones\"` "
     "scenario, the notched stage instead: xi on a notched sample pulled apart, with `crack_area` and `pull`"},
    {"calibration.fracture_energy_tolerance", "[-]", 0.05, {0, 0.5, true}, "relative, on G_f"},
    {"calibration.fracture_strain", "[-]", 1e-3, {0, 0.1, true},
     "the tension test goes to this strain; it must leave the sample carrying less than 5 % of its peak"},
    {"calibration.fracture_transits", "[-]", 200, {1, 1e5}, "its ramp, in P-wave transits"},
    {"calibration.crack_area", "[m^2]", 0, {0, kInf, true},
     "notched stage: the ligament the crack runs through; G_f = (work - elastic - kinetic energy at the end) / "
     "crack_area", KeyType::Number, "-"},
    {"calibration.pull", "name", "-",
     "notched stage: the `[[loading.zone]]` that pulls the sample apart; the run must leave its force below 5 % of "
     "its peak", KeyType::Text},
    {"calibration.tensile_strength", "[Pa]", 0, {0, kInf},
     "target splitting strength sigma_t of the Brazilian stage: identify T (C0 / T kept) on a cylinder loaded by "
     "zones, platens or FE strips, with `material.calibration` giving alpha, beta, gamma; 0: none"},
    {"calibration.tensile_tolerance", "[-]", 0.03, {0, 0.5, true}, "relative, on sigma_t (splitting or direct)"},
    {"calibration.direct_tensile_strength", "[Pa]", 0, {0, kInf},
     "target direct tensile strength of the T stage, on a uniaxial scenario: identify T (C0 and xi held) for the "
     "peak of a direct tension (fracture_strain over fracture_transits); with fracture_energy, T and xi together, "
     "from tensions to separation, before the strength stage; 0: none"},
    {"calibration.press", "name", "-",
     "the FE drive or platen that pushes; P in sigma_t = 2 P / (pi d L) is the peak, over the run's samples "
     "(`output.samples`), of the mean force on it and on the other drive or platen, the support (the press's own if "
     "its kind has not two)", KeyType::Text},
    {"calibration.interaction_factors", "list of numbers in (1, 10]", "-",
     "the pull-out stage (a scenario with `[fem.bond]`): lambda_a candidates; each runs the scenario's pull-out, and "
     "the one whose mean bond stress F / (pi phi l_b) against free-end slip is nearest the bond law given (RMS over "
     "slips 0 to s3, over tau_max) is written to calibration.toml's [bond]", KeyType::Numbers},
    {"calibration.slip_stiffnesses", "list of numbers > 0", "the law's",
     "pull-out stage: K_s candidates [Pa/m], every pair with lambda_a tried", KeyType::Numbers},
    {"calibration.pull_drive", "name", "-", "pull-out stage: the `[[fem.drive]]` that pulls the bar", KeyType::Text},
    {"calibration.free_end", "name", "-",
     "pull-out stage: the `[[fem.probe]]` at the bar's free end; `loading.duration` must take it past s3",
     KeyType::Text},
    {"calibration.bonded_length", "[m]", 0, {0, kInf, true}, "pull-out stage: l_b", KeyType::Number, "-"},
};
}  // namespace

std::span<const ScenarioKey> calibrationKeys() { return kKeys; }

void readCalibrationSection(const Input& in, Scenario& s) {
  Reader& r = in.r;
  [[maybe_unused]] const toml::table& root = in.root;
  [[maybe_unused]] const std::string& path = in.path;
  [[maybe_unused]] const auto& given = in.given;
  const LoadingSection& L = s.loading;
  const MaterialSection& m = s.material;
  s.calibration.tolerance = r.number("calibration.tolerance");
  s.calibration.maxIterations = int(r.integer("calibration.max_iterations"));
  s.calibration.compressiveStrength = r.number("calibration.compressive_strength");
  s.calibration.strengthTolerance = r.number("calibration.strength_tolerance");
  s.calibration.strengthStrain = r.number("calibration.strength_strain");
  s.calibration.strengthTransits = r.number("calibration.strength_transits");
  s.calibration.fractureEnergy = r.number("calibration.fracture_energy");
  s.calibration.fractureTolerance = r.number("calibration.fracture_energy_tolerance");
  s.calibration.fractureStrain = r.number("calibration.fracture_strain");
  s.calibration.fractureTransits = r.number("calibration.fracture_transits");
  s.calibration.tensileStrength = r.number("calibration.tensile_strength");
  s.calibration.tensileTolerance = r.number("calibration.tensile_tolerance");
  s.calibration.directTensileStrength = r.number("calibration.direct_tensile_strength");
  s.calibration.press = r.string("calibration.press", "");
  s.calibration.crackArea = r.number("calibration.crack_area");
  s.calibration.pull = r.string("calibration.pull", "");
  auto& c = s.calibration;
  c.interactionFactors = r.numbers("calibration.interaction_factors", 1, 10, true);
  c.slipStiffnesses = r.numbers("calibration.slip_stiffnesses", 0, kInf, true);
  c.pullDrive = r.string("calibration.pull_drive", "");
  c.freeEnd = r.string("calibration.free_end", "");
  c.bondedLength = r.number("calibration.bonded_length");
  if (!c.interactionFactors.empty()) {
    const toml::node* n = root.at_path("calibration.interaction_factors").node();
    if (s.fem.bonds.empty()) r.fail(n, "calibration.interaction_factors", "the pull-out stage needs a [fem.bond] law");
    if (!isNamed(s.fem.drives, c.pullDrive))
      r.fail(root.at_path(c.pullDrive.empty() ? "calibration" : "calibration.pull_drive").node(), "calibration.pull_drive",
             "name the [[fem.drive]] that pulls the bar" + (c.pullDrive.empty() ? "" : ": none is named '" + c.pullDrive + "'"));
    if (!isNamed(s.fem.probes, c.freeEnd))
      r.fail(root.at_path(c.freeEnd.empty() ? "calibration" : "calibration.free_end").node(), "calibration.free_end",
             "name the [[fem.probe]] at the bar's free end" + (c.freeEnd.empty() ? "" : ": none is named '" + c.freeEnd + "'"));
    if (!(c.bondedLength > 0))
      r.fail(n, "calibration.bonded_length", "give the bonded length l_b [m]: tau = F / (pi phi l_b)");
  } else {
    for (const char* key : {"calibration.slip_stiffnesses", "calibration.pull_drive", "calibration.free_end",
                            "calibration.bonded_length"})
      if (r.has(key)) r.fail(root.at_path(key).node(), key, "belongs to the pull-out stage: give calibration.interaction_factors");
  }
  if (L.test == LoadingTest::Zones && s.calibration.fractureEnergy > 0) {
    // xi on a notched sample: G_f = dissipated energy / the ligament's area.
    const toml::node* n = root.at_path("calibration.fracture_energy").node();
    if (!(s.calibration.crackArea > 0))
      r.fail(n, "calibration.crack_area",
             "a zones run measures G_f over the area the crack runs through: give the ligament's area [m^2]");
    const auto& pull = s.calibration.pull;
    if (pull.empty()) r.fail(n, "calibration.pull", "name the [[loading.zone]] that pulls the sample apart");
    if (!isNamed(L.zones, pull))
      r.fail(root.at_path("calibration.pull").node(), "calibration.pull",
             "no [[loading.zone]] is named \"" + pull + "\"");
    if (s.calibration.tensileStrength > 0)
      r.fail(n, "calibration.fracture_energy",
             "identify xi (a notched sample) and T (the Brazilian test) in two scenarios, not one");
  } else if (s.calibration.crackArea > 0 || !s.calibration.pull.empty()) {
    const char* key = s.calibration.crackArea > 0 ? "calibration.crack_area" : "calibration.pull";
    r.fail(root.at_path(key).node(), key,
           "belongs to xi on a notched sample: loading.test = \"zones\" and calibration.fracture_energy");
  }
  if (s.calibration.tensileStrength > 0) {
    const toml::node* n = root.at_path("calibration.tensile_strength").node();
    if (L.test != LoadingTest::Zones || s.geometry.spec.kind != ShapeKind::Cylinder)
      r.fail(n, "calibration.tensile_strength",
             "T is identified in the Brazilian test: a cylinder (geometry.shape = \"cylinder\") loaded by zones, "
             "platens or FE strips (loading.test = \"zones\")");
    if (s.calibration.press.empty())
      r.fail(n, "calibration.press", "name the FE drive or platen whose peak force P gives sigma_t = 2 P / (pi d L)");
    const auto& press = s.calibration.press;
    if (!isNamed(L.platens, press) && !isNamed(s.fem.drives, press))
      r.fail(root.at_path("calibration.press").node(), "calibration.press",
             "no [[loading.platen]] or [[fem.drive]] is named \"" + press + "\"");
  }
  if (s.calibration.directTensileStrength > 0) {
    const toml::node* n = root.at_path("calibration.direct_tensile_strength").node();
    if (L.test == LoadingTest::Zones || L.test == LoadingTest::Shear)
      r.fail(n, "calibration.direct_tensile_strength",
             "T for a direct tensile strength is identified on a uniaxial scenario (loading.test = \"compression\" or "
             "\"tension\"), the one alpha, beta, gamma are identified on");
  }
  for (auto [key, target] : {std::pair{"calibration.compressive_strength", s.calibration.compressiveStrength},
                             {"calibration.direct_tensile_strength", s.calibration.directTensileStrength},
                             {"calibration.fracture_energy", s.calibration.fractureEnergy},
                             {"calibration.tensile_strength", s.calibration.tensileStrength}})
    if (target > 0 && m.law != LinkLaw::Concrete)
      r.fail(root.at_path(key).node(), key,
             "identifying T, C0 or xi needs the concrete law: give material.tensile_strength, cohesion, "
             "friction_angle, contact_friction_angle, softening (first guesses of the identified ones)");
}

}  // namespace demix::scenario_input
