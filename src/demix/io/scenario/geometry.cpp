// [geometry]
#include "demix/io/scenario/reader.hpp"

namespace demix::scenario_input {

void readGeometry(const Input& in, Scenario& s) {
  Reader& r = in.r;
  [[maybe_unused]] const toml::table& root = in.root;
  [[maybe_unused]] const std::string& path = in.path;
  [[maybe_unused]] const auto& given = in.given;
  auto& g = s.geometry;
  g.shape = r.string("geometry.shape", "box", {"box", "cylinder", "notched_plate", "beam", "mesh_file"});
  if (g.shape == "box" || g.shape == "beam") {
    g.spec.kind = ShapeKind::Box;
    g.spec.size = r.positiveVec3("geometry.size", g.shape == "beam" ? Vec3(1.3, 0.15, 0.2) : Vec3(0.1, 0.1, 0.2));
  } else if (g.shape == "cylinder") {
    g.spec.kind = ShapeKind::Cylinder;
    g.spec.diameter = r.number("geometry.diameter", 0.16, 0, kInf, true);
    g.spec.length = r.number("geometry.length", 0.32, 0, kInf, true);
  } else if (g.shape == "notched_plate") {
    g.spec.kind = ShapeKind::NotchedPlate;
    g.spec.width = r.number("geometry.width", 0.2, 0, kInf, true);
    g.spec.height = r.number("geometry.height", 0.2, 0, kInf, true);
    g.spec.thickness = r.number("geometry.thickness", 0.05, 0, kInf, true);
    g.spec.notchDepth = r.number("geometry.notch_depth", 0.025, 0, 0.5 * g.spec.width, true, true);
    g.spec.notchWidth = r.number("geometry.notch_width", 0.005, 0, g.spec.height, true, true);
  } else {
    if (!r.has("geometry.file"))
      r.fail(root.at_path("geometry.shape").node(), "geometry.file", "shape = \"mesh_file\" needs the key file = \"path.msh\"");
    g.meshFile = in.pathKey("geometry.file");
  }
  if (!g.fromMeshFile()) {
    if (r.has("geometry.element_size") && r.has("geometry.tets_per_edge"))
      r.fail(root.at_path("geometry.tets_per_edge").node(), "geometry.tets_per_edge",
             "give either element_size or tets_per_edge, not both");
    g.elementSize = r.number("geometry.element_size", 0, 0, kInf, true);
    g.tetsPerEdge = int(r.integer("geometry.tets_per_edge", 0, 1, 1000));
  }
}

}  // namespace demix::scenario_input
