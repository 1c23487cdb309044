// [geometry]
#include "demix/io/scenario/reader.hpp"

namespace demix::scenario_input {

namespace {
const ScenarioKey kKeys[] = {
    {"geometry.shape", "\"box\", \"cylinder\", \"notched_plate\", \"beam\", \"mesh_file\"", "\"box\"",
     "what to mesh", KeyType::Text},
    {"geometry.size", "[lx, ly, lz] > 0", "box [0.1, 0.1, 0.2]; beam [1.3, 0.15, 0.2]", "box / beam spans [0, size] [m]",
     KeyType::Vector},
    {"geometry.diameter", "[m]", 0.16, {0, kInf, true}, "cylinder, axis along z from z = 0"},
    {"geometry.length", "[m]", 0.32, {0, kInf, true}, "cylinder, along z"},
    {"geometry.width", "[m]", 0.2, {0, kInf, true}, "notched plate spans [0, width] x [0, height] x [0, thickness]"},
    {"geometry.height", "[m]", 0.2, {0, kInf, true}, "notched plate, along y"},
    {"geometry.thickness", "[m]", 0.05, {0, kInf, true}, "notched plate, along z"},
    {"geometry.notch_depth", "[m]", 0.025, {0, kInf, true}, "notches cut from x = 0 and x = width; below width / 2"},
    {"geometry.notch_width", "[m]", 0.005, {0, kInf, true},
     "centred at y = height / 2, through the thickness; below height"},
    {"geometry.file", "path", "required for mesh_file",
     "Gmsh .msh (format 4, ASCII or binary), relative to the scenario's folder", KeyType::Text},
    {"geometry.element_size", "[m]", 0, {0, kInf, true},
     "target tet edge; give it or `tets_per_edge`, not both. With neither: if `packing.rmin/rmax` are given, "
     "`packing.edge_to_diameter` x mean diameter (the seed's ratio); otherwise 4 tets per edge",
     KeyType::Number, "see `what`"},
    {"geometry.tets_per_edge", "[-]", 0, {1, 1000},
     "element size = smallest dimension / n (box: smallest edge, cylinder: diameter, plate: thickness)",
     KeyType::Integer, "see element_size"},
};
}  // namespace

std::span<const ScenarioKey> geometryKeys() { return kKeys; }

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
    g.spec.diameter = r.number("geometry.diameter");
    g.spec.length = r.number("geometry.length");
  } else if (g.shape == "notched_plate") {
    g.spec.kind = ShapeKind::NotchedPlate;
    g.spec.width = r.number("geometry.width");
    g.spec.height = r.number("geometry.height");
    g.spec.thickness = r.number("geometry.thickness");
    g.spec.notchDepth = r.number("geometry.notch_depth");
    g.spec.notchWidth = r.number("geometry.notch_width");
    if (!(g.spec.notchDepth < 0.5 * g.spec.width))
      r.fail(root.at_path("geometry.notch_depth").node(), "geometry.notch_depth",
             fmt::format("expected less than width / 2 = {:g}, got {:g}", 0.5 * g.spec.width, g.spec.notchDepth));
    if (!(g.spec.notchWidth < g.spec.height))
      r.fail(root.at_path("geometry.notch_width").node(), "geometry.notch_width",
             fmt::format("expected less than height = {:g}, got {:g}", g.spec.height, g.spec.notchWidth));
  } else {
    if (!r.has("geometry.file"))
      r.fail(root.at_path("geometry.shape").node(), "geometry.file", "shape = \"mesh_file\" needs the key file = \"path.msh\"");
    g.meshFile = in.pathKey("geometry.file");
  }
  if (!g.fromMeshFile()) {
    if (r.has("geometry.element_size") && r.has("geometry.tets_per_edge"))
      r.fail(root.at_path("geometry.tets_per_edge").node(), "geometry.tets_per_edge",
             "give either element_size or tets_per_edge, not both");
    g.elementSize = r.number("geometry.element_size");
    g.tetsPerEdge = int(r.integer("geometry.tets_per_edge"));
  }
}

}  // namespace demix::scenario_input
