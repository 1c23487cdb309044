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

namespace {
double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

Assembly obtainAssembly(const Scenario& s, const CommonArgs& args, TetMesh& mesh, nlohmann::json& info) {
  if (!s.assemblyFile.empty()) {
    Assembly a = loadAssembly(s.assemblyFile);
    info["assembly"] = s.assemblyFile;
    return a;
  }
  const double limit = args.maxMemoryGiB * double(1 << 30);
  // What sets the size, for the message: the key the user would change.
  const auto& g = s.geometry;
  const std::string sizeKey = g.shape == "mesh_file"     ? "geometry.file = \"" + g.meshFile + "\""
                              : g.elementSize > 0       ? fmt::format("geometry.element_size = {:g}", g.elementSize)
                              : g.tetsPerEdge > 0       ? fmt::format("geometry.tets_per_edge = {}", g.tetsPerEdge)
                              : s.packing.rmin > 0      ? fmt::format("packing.rmin = {:g}", s.packing.rmin)
                                                        : std::string("geometry.size");
  auto t0 = std::chrono::steady_clock::now();
  double h = 0;
  if (g.shape == "mesh_file") {
    mesh = readGmshFile(g.meshFile);
  } else {
    h = targetElementSize(s);
    if (std::string w = unitsWarning(g.spec.largestExtent()); !w.empty())
      fmt::print(stderr, "demix: warning: {}: {}\n", s.path, w);
    const double rmean = s.packing.rmin > 0 ? 0.5 * (s.packing.rmin + s.packing.rmax) : h / (2 * s.packing.edgeToDiameter);
    guardSize(estimateSize(g.spec.volume(), h, rmean), limit, s.path + ": " + sizeKey);
    fmt::print(stderr, "demix: meshing {} with element size {:.4g} m\n", g.shape, h);
    mesh = meshShape(g.spec, h);
  }
  checkInterrupt();
  const double tMesh = secondsSince(t0);
  EdgeStats edges = edgeStats(mesh);
  RadiusRange radii = resolveRadii(mesh, s.packing);
  if (g.shape == "mesh_file")
    if (std::string w = unitsWarning(mesh.bounds().size().maxCoeff()); !w.empty())
      fmt::print(stderr, "demix: warning: {}: {}\n", g.meshFile, w);
  guardSize(estimateSize(mesh.volume(), 0, 0.5 * (radii.rmin + radii.rmax), double(mesh.n_tets())), limit,
            s.path + ": " + sizeKey);
  fmt::print(stderr, "demix: {} nodes, {} tets, mean edge {:.4g} m; radii [{:.4g}, {:.4g}] m\n", mesh.n_nodes(),
             mesh.n_tets(), edges.mean, radii.rmin, radii.rmax);
  auto t1 = std::chrono::steady_clock::now();
  PaddingReport report;
  Assembly a = padMesh(mesh, s.packing, &report);
  const double tPad = secondsSince(t1);
  info["mesh"] = {{"source", s.geometry.shape == "mesh_file" ? s.geometry.meshFile : s.geometry.shape},
                  {"element_size", h},
                  {"nodes", mesh.n_nodes()},
                  {"tets", mesh.n_tets()},
                  {"boundary_faces", mesh.boundaryFaces.size()},
                  {"volume", mesh.volume()},
                  {"edges", toJson(edges)}};
  info["padding"] = {{"rmin", radii.rmin},
                     {"rmax", radii.rmax},
                     {"seed", s.packing.seed},
                     {"overlap_tolerance", s.packing.overlapTolerance},
                     {"stages", toJson(report)}};
  info["timing"] = {{"mesh_seconds", tMesh}, {"pad_seconds", tPad}};
  fmt::print(stderr, "demix: {} spheres in {:.2f} s\n", a.size(), tPad);
  return a;
}

MicroMacroParams materialParams(const Scenario& s) {
  const auto& m = s.material;
  auto need = [&](const std::optional<double>& v, const char* key, const char* hint) {
    if (!v) throw InputError(s.path + ": key 'material." + key + "' is required (" + hint + ")");
    return *v;
  };
  const char* packing = "or material.calibration = \"calibration.toml\" from demix calibrate";
  MicroMacroParams p;
  p.youngModulus = need(m.youngModulus, "young_modulus", "[Pa]");
  p.poissonRatio = need(m.poissonRatio, "poisson_ratio", "[-]");
  p.alpha = need(m.alpha, "alpha", packing);
  p.beta = need(m.beta, "beta", packing);
  p.gamma = need(m.gamma, "gamma", packing);
  try {
    validate(p);
  } catch (const InputError& e) {
    throw InputError(s.path + ": " + e.what());
  }
  return p;
}

DemControls demControls(const Scenario& s) {
  DemControls c;
  if (!s.material.density) throw InputError(s.path + ": key 'material.density' is required [kg/m^3]");
  c.density = *s.material.density;
  c.interactionRange = s.interactionRange;
  c.timeStep = s.dem.timeStep;
  c.timeStepSafety = s.dem.timeStepSafety;
  c.samples = s.output.samples;
  c.frames = s.output.vtk ? s.output.frames : 0;
  const auto& m = s.material;
  if (m.tensileStrength) {
    c.fracture = ConcreteParams{*m.tensileStrength, *m.cohesion, *m.frictionAngle, *m.softening};
    c.contactFrictionAngle = *m.contactFrictionAngle;
    c.strainRate = m.strainRate;
    try {
      validate(*c.fracture);
    } catch (const InputError& e) {
      throw InputError(s.path + ": " + e.what());
    }
  }
  return c;
}

LabTestSpec labTestSpec(const Scenario& s) {
  const auto& L = s.loading;
  if (L.test == LoadingTest::None || L.test == LoadingTest::Zones)
    throw InputError(s.path + ": key 'loading.test' is required: \"compression\", \"tension\" or \"shear\"");
  LabTestSpec t;
  t.kind = L.test == LoadingTest::Shear ? LabTestSpec::Kind::Shear : LabTestSpec::Kind::Uniaxial;
  t.axis = L.axis;
  t.shearDirection = L.shearDirection;
  t.strain = L.test == LoadingTest::Compression ? -L.strain : L.strain;
  t.duration = L.duration;
  t.transits = L.transits;
  t.hold = L.hold;
  t.zoneThickness = L.zoneThickness;
  return t;
}

ZoneLoading zoneLoading(const Scenario& s, const DemControls& controls) {
  ZoneLoading loading;
  loading.zones = s.loading.zones;
  loading.platens = s.loading.platens;
  loading.fem = s.fem;
  loading.feFrictionAngle = s.fem.contactFrictionAngle.value_or(controls.contactFrictionAngle);
  loading.gravity = s.loading.gravity;
  loading.duration = s.loading.duration;
  loading.stopForce = s.loading.stopForce;
  loading.stopAfterPeak = s.loading.stopAfterPeak;
  loading.stopAbove = s.loading.stopAbove;
  return loading;
}

nlohmann::json toJson(const LabTestResult& r) {
  return {{"young_modulus", r.youngModulus},
          {"poisson_ratio", r.poissonRatio},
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
