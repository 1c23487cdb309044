#pragma once
// ParaView-readable VTK XML files (.vtu) of spheres and tet meshes.
#include <string>

#include "demix/mesh/tet_mesh.hpp"
#include "demix/packing/assembly.hpp"

namespace demix {

/// One vertex cell per sphere; point data "radius" [m], "id", "group".
/// In ParaView: Glyph filter, sphere glyph, scale by "radius" (factor 2 for the diameter glyph).
void writeSpheresVtu(const Assembly& a, const std::string& path);

/// Tetrahedra with cell data "group" (physical volume tag).
void writeMeshVtu(const TetMesh& mesh, const std::string& path);

}  // namespace demix
