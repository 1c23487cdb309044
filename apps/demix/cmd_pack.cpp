// demix pack / demix metrics
#include <fmt/core.h>

#include "commands.hpp"
#include "common.hpp"
#include "demix/run/plot_script.hpp"
#include "demix/io/assembly_file.hpp"
#include "demix/io/output_dir.hpp"
#include "demix/io/summary.hpp"
#include "demix/io/vtk_output.hpp"
#include "demix/mesh/gmsh_mesher.hpp"
#include "demix/packing/metrics.hpp"

namespace demix::cli {

int pack(const CommonArgs& args) {
  Scenario s = scenarioOf(args);
  OutputDir out(outputDirectory(s, args), "pack", args.scenario);
  TetMesh mesh;
  nlohmann::json info;
  Assembly a = obtainAssembly(s, args, mesh, info);
  const bool hasMesh = mesh.n_tets() > 0;

  MetricsOptions mo;
  mo.interactionRange = s.interactionRange;
  PackingMetrics m = computeMetrics(a, hasMesh ? &mesh : nullptr, mo);
  fmt::print(stderr, "demix: solid fraction {:.3f} (probe {:.3f}), coordination {:.2f} at {}\n", m.solidFraction,
             m.probeSolidFraction, m.coordination, s.interactionRange);

  nlohmann::json files = {"assembly.dea"};
  saveAssembly(a, out.file("assembly.dea").string());
  if (hasMesh) {
    writeGmshFile(mesh, out.file("mesh.msh").string());
    files.push_back("mesh.msh");
  }
  if (s.output.vtk) {
    writeSpheresVtu(a, out.file("spheres.vtu").string());
    files.push_back("spheres.vtu");
    if (hasMesh) {
      writeMeshVtu(mesh, out.file("mesh.vtu").string());
      files.push_back("mesh.vtu");
    }
  }
  if (s.output.plots) {
    files.push_back("radius_histogram.png");
    files.push_back("rosettes.png");
  }
  nlohmann::json j = {{"command", "pack"}, {"demix_version", DEMIX_VERSION}, {"scenario", args.scenario},
                      {"title", s.title},  {"metrics", toJson(m)},           {"files", files}};
  j.update(info);
  writeJson(j, out.file("summary.json").string());
  if (s.output.plots)
    if (const std::string why = runPlotScript("plot_packing.py", out.file("").string()); !why.empty()) printNote(why);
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

}  // namespace demix::cli
