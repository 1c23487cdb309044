#include "common.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>

#include "demix/core/child_process.hpp"
#include "demix/core/error.hpp"
#include "demix/core/interrupt.hpp"
#include "demix/io/assembly_file.hpp"
#include "demix/io/summary.hpp"
#include "demix/mesh/gmsh_mesher.hpp"
#include "demix/packing/size_guard.hpp"
#include "demix/packing/sphere_padder.hpp"

namespace fs = std::filesystem;

namespace demix::cli {

void printNote(const std::string& line) { fmt::print(stderr, "demix: {}\n", line); }

Assembly obtainAssembly(const Scenario& s, const CommonArgs& args, TetMesh& mesh, nlohmann::json& info) {
  return demix::obtainAssembly(s, args.maxMemoryGiB, mesh, info, printNote);
}






nlohmann::json toJson(const LabTestResult& r) {
  nlohmann::json j = {
          {"shear_modulus", r.shearModulus},
          {"stress", r.stress},
          {"strain", r.strain},
          {"kinetic_to_elastic", r.kineticToElastic},
          {"max_kinetic_to_elastic", r.maxKineticToElastic},
          {"time_step", r.timeStep},
          {"critical_time_step", r.criticalTimeStep},
          {"time_step_limited_by", r.timeStepRotational ? "rotation" : "translation"},
          {"steps", r.steps},
          {"duration", r.duration},
          {"particles", r.particles},
          {"links", r.links},
          {"links_per_particle", r.particles ? 2.0 * double(r.links) / double(r.particles) : 0.0},
          {"peak_stress", r.peakStress},
          {"strain_at_peak", r.strainAtPeak},
          {"broken_links", r.brokenLinks},
          {"broken_in_shear", r.brokenInShear},
          {"fragments", r.fragments.seed.n_fragments()},
          {"largest_fragment", r.fragments.seed.size.empty() ? 0 : r.fragments.seed.size[0]},
          {"dissipated_energy", r.dissipated},
          {"strain_tensor",
           {{r.fit.strain(0, 0), r.fit.strain(0, 1), r.fit.strain(0, 2)},
            {r.fit.strain(1, 0), r.fit.strain(1, 1), r.fit.strain(1, 2)},
            {r.fit.strain(2, 0), r.fit.strain(2, 1), r.fit.strain(2, 2)}}}};
  // A test that failed without an elastic sample has no moduli to give.
  if (r.moduliAt != LabTestResult::ModuliAt::Nowhere) {
    j["young_modulus"] = r.youngModulus;
    j["poisson_ratio"] = r.poissonRatio;
  }
  if (r.moduliAt == LabTestResult::ModuliAt::ElasticWindow)
    j["moduli_window"] = {{"up_to_share_of_peak", kElasticWindowShare},
                          {"stress", r.windowStress},
                          {"strain", r.windowStrain}};
  return j;
}

void runPlotScript(const std::string& script, const std::string& dir) {
  const char* scriptsEnv = std::getenv("DEMIX_SCRIPTS_DIR");
  const char* pythonEnv = std::getenv("DEMIX_PYTHON");
  const std::string scripts = scriptsEnv ? scriptsEnv : DEMIX_SCRIPTS_DIR;
  const std::string python = pythonEnv ? pythonEnv : fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::vector<std::string> argv = {python, scripts + "/" + script, dir};
  if (int status = runChild(argv); status != 0)
    fmt::print(stderr, "demix: warning: plotting failed ({} {} {} exited with {}); the results are complete "
               "without the figure (install python3-matplotlib, or set output.plots = false)\n",
               argv[0], argv[1], argv[2], status);
}

Scenario scenarioOf(const CommonArgs& args) {
  Scenario s = loadScenario(args.scenario, args.overrides);
  for (const auto& w : s.warnings) fmt::print(stderr, "demix: warning: {}\n", w);
  return s;
}

std::string outputDirectory(const Scenario& s, const CommonArgs& args) {
  return args.output.empty() ? s.output.directory : args.output;
}

}  // namespace demix::cli
