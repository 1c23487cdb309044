#pragma once
// ParaView-readable VTK XML files (.vtu) of spheres and tet meshes.
#include <string>

#include "demix/mesh/tet_mesh.hpp"
#include "demix/packing/assembly.hpp"

class vtkUnstructuredGrid;

namespace demix {

/// `grid` as a .vtu file, binary (or appended raw, for frames); a file VTK
/// could not write is a FileError naming it and the cause (core/file_write.hpp).
void writeVtu(vtkUnstructuredGrid* grid, const std::string& path, bool appended = false);

/// One vertex cell per sphere; point data "radius" [m], "id", "group".
/// In ParaView: Glyph filter, sphere glyph, scale by "radius" (factor 2 for the diameter glyph).
void writeSpheresVtu(const Assembly& a, const std::string& path);

/// Tetrahedra with cell data "group" (physical volume tag).
void writeMeshVtu(const TetMesh& mesh, const std::string& path);

}  // namespace demix
