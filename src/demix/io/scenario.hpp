#pragma once
// Scenario files (TOML): SI units; sections [geometry], [packing],
// [material], [loading], [output]. Every key is documented in
// docs/scenario.md. Unknown keys, wrong types and out-of-range values throw
// InputError naming the file, the line and the key.
#include <optional>
#include <string>
#include <vector>

#include "demix/mesh/gmsh_mesher.hpp"
#include "demix/packing/sphere_padder.hpp"

namespace demix {

struct GeometrySection {
  std::string shape = "box";       ///< box | cylinder | notched_plate | beam | mesh_file
  ShapeSpec spec;                  ///< built-in shape dimensions [m]
  double elementSize = 0;          ///< target tet edge [m] (0: from tets_per_edge)
  int tetsPerEdge = 0;             ///< tets along the shape's reference length
  std::string meshFile;            ///< for shape = "mesh_file", resolved against the scenario's folder
};

struct MaterialSection {
  std::optional<double> density;       ///< [kg/m^3]
  std::optional<double> youngModulus;  ///< [Pa]
  std::optional<double> poissonRatio;  ///< [-]
};

struct OutputSection {
  std::string directory = "demix-out";  ///< results folder, relative to the working directory
  bool vtk = true;                      ///< spheres.vtu, mesh.vtu
  bool plots = true;                    ///< PNG plots through matplotlib
};

struct Scenario {
  std::string path;  ///< the file it came from
  std::string title;
  GeometrySection geometry;
  PaddingParams packing;
  double interactionRange = 1.2;  ///< links join pairs closer than this x (R_I + R_J) [-]
  MaterialSection material;
  OutputSection output;
};

/// Parse and validate. `overrides` are "dotted.key=toml-value" strings
/// (from --set) applied over the file before validation.
Scenario loadScenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// The element size a scenario asks for, given the padding radii (if set).
double targetElementSize(const Scenario& s);

}  // namespace demix
