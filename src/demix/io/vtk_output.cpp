#include "demix/io/vtk_output.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkErrorCode.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cerrno>

#include "demix/core/error.hpp"
#include "demix/core/file_write.hpp"

namespace demix {

void writeVtu(vtkUnstructuredGrid* grid, const std::string& path, bool appended) {
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  w->SetFileName(path.c_str());
  w->SetInputData(grid);
  if (appended) {
    w->SetDataModeToAppended();
    w->EncodeAppendedDataOff();
  } else {
    w->SetDataModeToBinary();
  }
  const bool ok = w->Write() == 1;  // VTK's writer may return 1 with a file it could not write
  if (!ok || w->GetErrorCode() != vtkErrorCode::NoError)
    throwWriteError(path, w->GetErrorCode() == vtkErrorCode::OutOfDiskSpaceError ? ENOSPC : errno);
}

void writeSpheresVtu(const Assembly& a, const std::string& path) {
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(vtkIdType(a.size()));
  vtkNew<vtkDoubleArray> radius;
  radius->SetName("radius");
  radius->SetNumberOfValues(vtkIdType(a.size()));
  vtkNew<vtkIntArray> id, group;
  id->SetName("id");
  group->SetName("group");
  id->SetNumberOfValues(vtkIdType(a.size()));
  group->SetNumberOfValues(vtkIdType(a.size()));
  vtkNew<vtkCellArray> cells;
  for (std::size_t i = 0; i < a.size(); ++i) {
    pts->SetPoint(vtkIdType(i), a.center[i].data());
    radius->SetValue(vtkIdType(i), a.radius[i]);
    id->SetValue(vtkIdType(i), int(i));
    group->SetValue(vtkIdType(i), a.group[i]);
    vtkIdType v = vtkIdType(i);
    cells->InsertNextCell(1, &v);
  }
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(pts);
  grid->SetCells(VTK_VERTEX, cells);
  grid->GetPointData()->AddArray(radius);
  grid->GetPointData()->AddArray(id);
  grid->GetPointData()->AddArray(group);
  grid->GetPointData()->SetActiveScalars("radius");
  writeVtu(grid, path);
}

void writeMeshVtu(const TetMesh& mesh, const std::string& path) {
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(vtkIdType(mesh.n_nodes()));
  for (std::size_t i = 0; i < mesh.n_nodes(); ++i) pts->SetPoint(vtkIdType(i), mesh.nodes[i].data());
  vtkNew<vtkCellArray> cells;
  vtkNew<vtkIntArray> group;
  group->SetName("group");
  for (std::size_t t = 0; t < mesh.n_tets(); ++t) {
    vtkIdType ids[4] = {mesh.tets[t][0], mesh.tets[t][1], mesh.tets[t][2], mesh.tets[t][3]};
    cells->InsertNextCell(4, ids);
    group->InsertNextValue(mesh.tetGroup[t]);
  }
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(pts);
  grid->SetCells(VTK_TETRA, cells);
  grid->GetCellData()->AddArray(group);
  writeVtu(grid, path);
}

}  // namespace demix
