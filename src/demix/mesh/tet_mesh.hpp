#pragma once
// A linear tetrahedral mesh of the structure, with its physical groups.
#include <array>
#include <string>
#include <vector>

#include "demix/core/vec3.hpp"

namespace demix {

/// A named physical group as in Gmsh: dimension 3 (volumes) or 2 (surfaces).
struct PhysicalGroup {
  int dim = 3;
  int tag = 0;
  std::string name;
};

/// Tetrahedral mesh. Invariants after `finalize()`: every tet has positive
/// volume (node order fixed if needed), `boundaryFaces` are the faces used by
/// exactly one tet, oriented outward.
struct TetMesh {
  std::vector<Vec3> nodes;                     ///< node positions [m]
  std::vector<std::array<int, 4>> tets;        ///< node indices per tet
  std::vector<int> tetGroup;                   ///< physical volume tag per tet (0: none)
  std::vector<std::size_t> tetTag;             ///< the mesh's own element tag per tet (empty: none)
  std::vector<std::array<int, 3>> boundaryFaces;  ///< outward triangles
  std::vector<int> faceGroup;                  ///< physical surface tag per boundary face (0: none)
  std::vector<PhysicalGroup> groups;

  std::size_t n_nodes() const { return nodes.size(); }
  std::size_t n_tets() const { return tets.size(); }

  /// Orient tets positively and extract the boundary. Throws InputError
  /// (naming `source` and the element's own tag) if the mesh has no tets, a
  /// degenerate tet, or a tet listed twice.
  void finalize(const std::string& source);
  /// Number nodes by their coordinates and tets and faces by their nodes:
  /// the same shape then gives the same mesh, whatever order the mesher
  /// produced (OCC booleans vary it from run to run).
  void sortCanonically();

  double tetVolume(std::size_t t) const;
  double volume() const;
  Box3 bounds() const;
  /// Unique edges (node index pairs, first < second).
  std::vector<std::array<int, 2>> edges() const;
  /// "element <tag>" (the mesh file's numbering), else "tetrahedron <k>" (1-based).
  std::string tetName(std::size_t t) const;
  /// Name of a group, or "" when the tag has no name.
  std::string groupName(int dim, int tag) const;
};

/// Edge-length statistics of a mesh [m].
struct EdgeStats {
  double min = 0, mean = 0, max = 0;
  std::size_t count = 0;
};
EdgeStats edgeStats(const TetMesh& mesh);

}  // namespace demix
