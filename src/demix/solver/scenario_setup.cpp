#include "demix/solver/scenario_setup.hpp"

#include "demix/dem/link_laws.hpp"

#include <fmt/format.h>

#include <chrono>

#include "demix/core/error.hpp"
#include "demix/core/stage.hpp"
#include "demix/core/interrupt.hpp"
#include "demix/dem/particles.hpp"
#include "demix/io/assembly_file.hpp"
#include "demix/io/summary.hpp"
#include "demix/mesh/gmsh_mesher.hpp"
#include "demix/packing/resolution.hpp"
#include "demix/packing/size_guard.hpp"
#include "demix/packing/sphere_padder.hpp"

namespace demix {

namespace {
double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// What the DEs weigh (docs/dem.md, "Mass"), for the summary.
nlohmann::json massInfo(const Assembly& a, std::optional<double> density) {
  const double scale = massScale(a);
  nlohmann::json j = {{"scale", scale}, {"meshed_volume", a.volume}};
  if (density) j["total"] = scale * *density * a.sphereVolume();
  return j;
}
}  // namespace

Assembly obtainAssembly(const Scenario& s, double maxMemoryGiB, TetMesh& mesh, nlohmann::json& info, const Note& say,
                        const Assembly* packed) {
  auto note = [&](const std::string& line) {
    if (say) say(line);
  };
  const double limit = maxMemoryGiB * double(1 << 30);
  if (!s.assemblyFile.empty()) {
    Assembly a = [&] {
      const Stage stage("reading " + s.assemblyFile);
      return loadAssembly(s.assemblyFile);
    }();
    guardSize(estimateRunSize(double(a.size())), limit, s.path + ": packing.assembly = \"" + s.assemblyFile + "\"");
    info["assembly"] = s.assemblyFile;
    if (!(a.volume > 0))
      note(fmt::format("warning: {}: the meshed volume is not known (a version 1 file), so the DEs weigh only "
                       "their spheres, about 2/3 of the concrete; pack it again to weigh rho x V (docs/dem.md, Mass)",
                       s.assemblyFile));
    info["mass"] = massInfo(a, s.material.density);
    return a;
  }
  // What sets the size, for the message: the key the user would change.
  const auto& g = s.geometry;
  const std::string sizeKey = g.fromMeshFile()     ? "geometry.file = \"" + g.meshFile + "\""
                              : g.elementSize > 0       ? fmt::format("geometry.element_size = {:g}", g.elementSize)
                              : g.tetsPerEdge > 0       ? fmt::format("geometry.tets_per_edge = {}", g.tetsPerEdge)
                              : s.packing.rmin > 0      ? fmt::format("packing.rmin = {:g}", s.packing.rmin)
                                                        : std::string("geometry.size");
  auto t0 = std::chrono::steady_clock::now();
  double h = 0;
  if (g.fromMeshFile()) {
    const Stage stage("reading " + g.meshFile);
    mesh = readGmshFile(g.meshFile);
  } else {
    h = targetElementSize(s);
    if (std::string w = unitsWarning(g.spec.largestExtent()); !w.empty())
      note(fmt::format("warning: {}: {}", s.path, w));
    const double rmean = s.packing.rmin > 0 ? 0.5 * (s.packing.rmin + s.packing.rmax) : h / (2 * s.packing.edgeToDiameter);
    guardSize(estimateSize(g.spec.volume(), h, rmean), limit, s.path + ": " + sizeKey);
    note(fmt::format("meshing {} with element size {:.4g} m", g.shape, h));
    const Stage stage("meshing the " + g.shape);
    mesh = meshShape(g.spec, h);
  }
  checkInterrupt();
  const double tMesh = secondsSince(t0);
  EdgeStats edges = edgeStats(mesh);
  RadiusRange radii = resolveRadii(mesh, s.packing);
  if (g.fromMeshFile())
    if (std::string w = unitsWarning(mesh.bounds().size().maxCoeff()); !w.empty())
      note(fmt::format("warning: {}: {}", g.meshFile, w));
  guardSize(estimateSize(mesh.volume(), 0, 0.5 * (radii.rmin + radii.rmax), double(mesh.n_tets())), limit,
            s.path + ": " + sizeKey);
  note(fmt::format("{} nodes, {} tets, mean edge {:.4g} m; radii [{:.4g}, {:.4g}] m", mesh.n_nodes(),
             mesh.n_tets(), edges.mean, radii.rmin, radii.rmax));
  auto t1 = std::chrono::steady_clock::now();
  PaddingReport report;
  Assembly a = [&] {
    if (packed) {
      Assembly again = *packed;
      again.volume = mesh.volume();
      return again;
    }
    const Stage stage(fmt::format("padding the mesh ({} tets) with spheres", mesh.n_tets()));
    return padMesh(mesh, s.packing, &report);
  }();
  const double tPad = secondsSince(t1);
  info["mesh"] = {{"source", s.geometry.fromMeshFile() ? s.geometry.meshFile : s.geometry.shape},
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
                     {"size_distribution", s.packing.regularSizes ? "regular" : "greedy"},
                     {"stages", toJson(report)}};
  info["timing"] = {{"mesh_seconds", tMesh}, {"pad_seconds", tPad}};
  if (packed) info["padding"]["from_checkpoint"] = true;
  note(packed ? fmt::format("{} spheres, as the checkpoint holds them", a.size())
              : fmt::format("{} spheres in {:.2f} s", a.size(), tPad));
  info["mass"] = massInfo(a, s.material.density);
  const auto parts = thinnestParts(mesh);
  for (const VolumeThickness& v : parts)
    info["resolution"].push_back({{"group", v.group}, {"name", v.name}, {"thickness", v.thickness},
                                  {"rmax_across", v.thickness / radii.rmax}});
  if (const std::string w = resolutionWarning(parts, radii.rmax); !w.empty()) {
    if (s.thinMembersAccepted.empty()) note(fmt::format("warning: {}: {}", s.path, w));
    else info["resolution_accepted"] = s.thinMembersAccepted;  // a choice the scenario states
  }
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
  c.timeStepBound = s.dem.spectralStep ? TimeStepBound::Spectral : TimeStepBound::Gershgorin;
  c.rebalanceAbove = s.dem.rebalanceAbove;
  c.samples = s.output.samples;
  c.frames = s.output.vtk ? s.output.frames : 0;
  c.contributorKeys = s.contributorKeys;
  const auto& m = s.material;
  if (m.tensileStrength) {
    c.fracture = ConcreteParams{*m.tensileStrength, *m.cohesion, *m.frictionAngle, *m.softening, m.compaction};
    c.law = m.law;
    c.contactFrictionAngle = *m.contactFrictionAngle;
    c.strainRate = m.strainRate;
    c.rolling = m.rolling;
    c.contactRestitution = m.contactRestitution;
    try {
      if (linkLaw(c.law).softens) validate(*c.fracture);  // the brittle law has no xi to check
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
  loading.settle = s.loading.settle;
  return loading;
}

ZoneModel buildModel(const Scenario& s, double maxMemoryGiB, const Note& note) {
  if (s.loading.test != LoadingTest::Zones)
    throw InputError(s.path + ": a Model is built for zone runs (loading.test = \"zones\"); loading.test = \"" +
                     std::string(loadingTestName(s.loading.test)) +
                     "\" is a lab test: run it with demix run, or with run_lab_test in Python");
  const MicroMacroParams material = materialParams(s);
  const DemControls controls = demControls(s);
  TetMesh mesh;
  nlohmann::json info;
  const Assembly a = obtainAssembly(s, maxMemoryGiB, mesh, info, note);
  ZoneModel z = buildZoneModel(a, material, zoneLoading(s, controls), controls, mesh.n_tets() ? &mesh : nullptr, note);
  z.setup = std::move(info);
  return z;
}

}  // namespace demix
