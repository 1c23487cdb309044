// demix run: a quasi-static virtual test on the scenario's DE sample.
#include <fmt/core.h>
#include <fmt/os.h>

#include <chrono>
#include <memory>

#include "commands.hpp"
#include "common.hpp"
#include "demix/core/error.hpp"
#include "demix/core/progress.hpp"
#include "demix/io/output_dir.hpp"
#include "demix/io/summary.hpp"
#include "demix/io/vtk_series.hpp"

namespace demix::cli {

int run(const CommonArgs& args) {
  Scenario s = loadScenario(args.scenario, args.overrides);
  // Check every parameter before any long work.
  MicroMacroParams material = materialParams(s);
  DemControls controls = demControls(s);
  LabTestSpec spec = labTestSpec(s);
  OutputDir out(args.output.empty() ? s.output.directory : args.output);
  TetMesh mesh;
  nlohmann::json info;
  Assembly a = obtainAssembly(s, mesh, info);

  auto csv = fmt::output_file(out.file("series.csv").string());
  csv.print("time,nominal_strain,stress,kinetic_energy,elastic_energy,work,kinetic_to_elastic\n");
  std::unique_ptr<PvdSeries> series;
  if (s.output.vtk && controls.frames > 0) series = std::make_unique<PvdSeries>(out.file(""), "dem");
  std::unique_ptr<Progress> progress;
  LabObserver obs;
  obs.sample = [&](const DemSolver& solver, const LabSample& x) {
    csv.print("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g}\n", solver.time(), x.nominalStrain, x.stress,
              x.energy.kinetic, x.energy.elastic, x.energy.work,
              x.energy.elastic > 0 ? x.energy.kinetic / x.energy.elastic : 0.0);
  };
  if (series) obs.frame = [&](const DemSolver& solver, int frame) {
      series->writeFrame(solver.time(), frame, solver.particles(), solver.links());
    };
  obs.progress = [&](long step, long total) {
    if (!progress) progress = std::make_unique<Progress>(s.loading.test, std::size_t(total));
    progress->update(std::size_t(step));
  };

  nlohmann::json j = {{"command", "run"}, {"demix_version", DEMIX_VERSION}, {"scenario", args.scenario},
                      {"title", s.title}, {"test", s.loading.test},
                      {"material",
                       {{"young_modulus", material.youngModulus},
                        {"poisson_ratio", material.poissonRatio},
                        {"alpha", material.alpha},
                        {"beta", material.beta},
                        {"gamma", material.gamma},
                        {"density", controls.density},
                        {"interaction_range", controls.interactionRange}}}};
  j.update(info);
  auto t0 = std::chrono::steady_clock::now();
  LabTestResult r;
  try {
    r = runLabTest(a, material, spec, controls, obs);
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    // Keep what was good: the series so far, and say why it stopped.
    if (progress) progress->finish();
    csv.close();
    j["status"] = "unstable";
    j["error"] = e.what();
    writeJson(j, out.file("summary.json").string());
    out.commit();
    fmt::print(stderr, "demix: error: {}\ndemix: output up to the last good step in {}/\n", e.what(),
               out.finalPath().string());
    return 4;
  }
  if (progress) progress->finish();
  csv.close();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  j["status"] = "ok";
  j["result"] = toJson(r);
  if (spec.kind == LabTestSpec::Kind::Uniaxial)
    j["result"]["shear_modulus_from_e_nu"] = r.youngModulus / (2 * (1 + r.poissonRatio));
  j["timing"]["run_seconds"] = wall;
  j["timing"]["link_updates_per_second"] = wall > 0 ? double(r.links) * double(r.steps) / wall : 0.0;
  j["files"] = {"series.csv"};
  if (series)
    for (const auto& f : series->files()) j["files"].push_back(f);
  if (s.output.plots) j["files"].push_back("curves.png");
  writeJson(j, out.file("summary.json").string());
  if (s.output.plots) runPlotScript("plot_run.py", out.file("").string());
  out.commit();
  if (spec.kind == LabTestSpec::Kind::Uniaxial)
    fmt::print(stderr, "demix: E = {:.4g} Pa, nu = {:.4f}, kinetic/elastic = {:.2e} ({} steps of {:.3g} s, {:.1f} s)\n",
               r.youngModulus, r.poissonRatio, r.kineticToElastic, r.steps, r.timeStep, wall);
  else
    fmt::print(stderr, "demix: G = {:.4g} Pa, kinetic/elastic = {:.2e} ({} steps of {:.3g} s, {:.1f} s)\n",
               r.shearModulus, r.kineticToElastic, r.steps, r.timeStep, wall);
  fmt::print(stderr, "demix: results in {}/\n", out.finalPath().string());
  return 0;
}

}  // namespace demix::cli
