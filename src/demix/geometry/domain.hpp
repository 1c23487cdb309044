#pragma once
// Geometric queries on the volume of a tet mesh: is a point inside, and how
// far is it from the boundary surface.
#include <vector>

#include "demix/geometry/cell_grid.hpp"
#include "demix/mesh/tet_mesh.hpp"

namespace demix {

struct BoundaryDistance {
  double distance = 1e300;  ///< to the nearest boundary face [m]
  Vec3 closest{Vec3::Zero()};
  int face = -1;            ///< index into TetMesh::boundaryFaces, -1 if none within reach
};

/// Holds a reference to `mesh`: the mesh must outlive the Domain. Queries
/// are not thread-safe (one Domain per thread).
class Domain {
 public:
  explicit Domain(const TetMesh& mesh);

  /// Index of a tet containing p, or -1 if p lies outside the mesh.
  int locate(const Vec3& p) const;
  /// Nearest boundary face within `reach` of p (distance 1e300 if none).
  BoundaryDistance nearestBoundary(const Vec3& p, double reach) const;
  /// Boundary faces within `reach` of p as (distance, face), nearest first.
  void facesNear(const Vec3& p, double reach, std::vector<std::pair<double, int>>& out) const;
  /// Outward unit normal of a boundary face.
  const Vec3& faceNormal(int f) const { return faceNormal_[f]; }
  const TetMesh& mesh() const { return mesh_; }

 private:
  const TetMesh& mesh_;
  CellGrid tetGrid_, faceGrid_;
  std::vector<Vec3> faceNormal_;
  std::vector<Eigen::Matrix3d> tetInverse_;  // maps p - node0 to barycentric (l1, l2, l3)
  void nextQuery() const;
  mutable std::vector<std::uint32_t> stamp_;  // de-duplicates faces per query (not thread-safe)
  mutable std::uint32_t query_ = 0;
};

}  // namespace demix
