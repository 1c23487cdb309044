// demix: the command line.
//
//   demix pack SCENARIO.toml [-o DIR] [--set key=value]...
//       mesh (or read) the structure, pad it with spheres, write the
//       assembly, its ParaView files, metrics (summary.json) and plots.
//   demix metrics ASSEMBLY.dea [--mesh FILE.msh] [--range F]
//       packing metrics of a saved assembly, as JSON on stdout.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "demix/core/error.hpp"
#include "demix/core/progress.hpp"
#include "demix/io/assembly_file.hpp"
#include "demix/io/output_dir.hpp"
#include "demix/io/scenario.hpp"
#include "demix/io/summary.hpp"
#include "demix/io/vtk_output.hpp"
#include "demix/mesh/gmsh_mesher.hpp"
#include "demix/packing/metrics.hpp"
#include "demix/packing/sphere_padder.hpp"

namespace fs = std::filesystem;
using namespace demix;

namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string scriptsDir() {
  if (const char* env = std::getenv("DEMIX_SCRIPTS_DIR")) return env;
  return DEMIX_SCRIPTS_DIR;
}

// Debian's interpreter carries python3-matplotlib; another python3 earlier
// on PATH may not. DEMIX_PYTHON overrides.
std::string python() {
  if (const char* env = std::getenv("DEMIX_PYTHON")) return env;
  return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

void runPlotScript(const std::string& script, const fs::path& dir) {
  std::string cmd = fmt::format("'{}' '{}/{}' '{}'", python(), scriptsDir(), script, dir.string());
  if (std::system(cmd.c_str()) != 0)
    throw InputError(fmt::format("plotting failed ({}); install python3-matplotlib or set output.plots = false",
                                 cmd));
}

int pack(const std::string& scenarioPath, const std::string& outOverride, const std::vector<std::string>& sets) {
  auto t0 = std::chrono::steady_clock::now();
  Scenario s = loadScenario(scenarioPath, sets);
  OutputDir out(outOverride.empty() ? s.output.directory : outOverride);

  TetMesh mesh;
  double h = 0;
  if (s.geometry.shape == "mesh_file") {
    mesh = readGmshFile(s.geometry.meshFile);
  } else {
    h = targetElementSize(s);
    fmt::print(stderr, "demix: meshing {} with element size {:.4g} m\n", s.geometry.shape, h);
    mesh = meshShape(s.geometry.spec, h);
  }
  double tMesh = secondsSince(t0);
  EdgeStats edges = edgeStats(mesh);
  RadiusRange radii = resolveRadii(mesh, s.packing);
  fmt::print(stderr, "demix: {} nodes, {} tets, mean edge {:.4g} m; radii [{:.4g}, {:.4g}] m\n", mesh.n_nodes(),
             mesh.n_tets(), edges.mean, radii.rmin, radii.rmax);

  auto t1 = std::chrono::steady_clock::now();
  PaddingReport report;
  Assembly a = padMesh(mesh, s.packing, &report);
  double tPad = secondsSince(t1);

  MetricsOptions mo;
  mo.interactionRange = s.interactionRange;
  PackingMetrics m = computeMetrics(a, &mesh, mo);
  fmt::print(stderr, "demix: {} spheres in {:.2f} s, solid fraction {:.3f} (probe {:.3f}), coordination {:.2f} at {}\n",
             a.size(), tPad, m.solidFraction, m.probeSolidFraction, m.coordination, s.interactionRange);

  saveAssembly(a, out.file("assembly.dea").string());
  writeGmshFile(mesh, out.file("mesh.msh").string());
  if (s.output.vtk) {
    writeSpheresVtu(a, out.file("spheres.vtu").string());
    writeMeshVtu(mesh, out.file("mesh.vtu").string());
  }
  nlohmann::json j = {
      {"command", "pack"},
      {"demix_version", DEMIX_VERSION},
      {"scenario", scenarioPath},
      {"title", s.title},
      {"mesh",
       {{"source", s.geometry.shape == "mesh_file" ? s.geometry.meshFile : s.geometry.shape},
        {"element_size", h},
        {"nodes", mesh.n_nodes()},
        {"tets", mesh.n_tets()},
        {"boundary_faces", mesh.boundaryFaces.size()},
        {"volume", mesh.volume()},
        {"edges", toJson(edges)}}},
      {"padding",
       {{"rmin", radii.rmin},
        {"rmax", radii.rmax},
        {"seed", s.packing.seed},
        {"overlap_tolerance", s.packing.overlapTolerance},
        {"stages", toJson(report)}}},
      {"metrics", toJson(m)},
      {"timing", {{"mesh_seconds", tMesh}, {"pad_seconds", tPad}}},
      {"files", {"assembly.dea", "mesh.msh"}},
  };
  if (s.output.vtk) {
    j["files"].push_back("spheres.vtu");
    j["files"].push_back("mesh.vtu");
  }
  if (s.output.plots) {
    j["files"].push_back("radius_histogram.png");
    j["files"].push_back("rosettes.png");
  }
  writeJson(j, out.file("summary.json").string());
  if (s.output.plots) runPlotScript("plot_packing.py", out.file(""));
  out.commit();
  fmt::print(stderr, "demix: results in {}/\n", out.finalPath().string());
  return 0;
}

int metrics(const std::string& assemblyPath, const std::string& meshPath, double range) {
  Assembly a = loadAssembly(assemblyPath);
  TetMesh mesh;
  if (!meshPath.empty()) mesh = readGmshFile(meshPath);
  MetricsOptions mo;
  mo.interactionRange = range;
  PackingMetrics m = computeMetrics(a, meshPath.empty() ? nullptr : &mesh, mo);
  fmt::print("{}\n", toJson(m).dump(2));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"demix: DEM/FEM simulation of damage in reinforced concrete"};
  app.set_version_flag("--version", std::string("demix ") + DEMIX_VERSION);
  app.require_subcommand(1);
  bool progress = false, quiet = false;
  app.add_flag("--progress", progress, "Show progress lines even when stderr is not a terminal");
  app.add_flag("--quiet", quiet, "Never show progress lines");

  std::string scenario, outDir;
  std::vector<std::string> sets;
  auto* packCmd = app.add_subcommand("pack", "Mesh and pad a structure with spheres; write assembly, VTK, metrics, plots");
  packCmd->add_option("scenario", scenario, "Scenario file (TOML)")->required();
  packCmd->add_option("-o,--output", outDir, "Output directory (default: [output] directory)");
  packCmd->add_option("--set", sets, "Override a scenario key: --set geometry.tets_per_edge=5");

  std::string assembly, meshFile;
  double range = 1.2;
  auto* metricsCmd = app.add_subcommand("metrics", "Packing metrics of a saved assembly (JSON on stdout)");
  metricsCmd->add_option("assembly", assembly, "Assembly file (.dea)")->required();
  metricsCmd->add_option("--mesh", meshFile, "Gmsh mesh of the domain (for volume and solid fraction)");
  metricsCmd->add_option("--range", range, "Interaction-range factor on R_I + R_J")->check(CLI::Range(1.0, 3.0));

  CLI11_PARSE(app, argc, argv);
  Progress::setMode(quiet ? 0 : progress ? 1 : -1);
  try {
    if (*packCmd) return pack(scenario, outDir, sets);
    if (*metricsCmd) return metrics(assembly, meshFile, range);
  } catch (const InputError& e) {
    fmt::print(stderr, "demix: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "demix: internal error: {}\n", e.what());
    return 3;
  }
  return 0;
}
