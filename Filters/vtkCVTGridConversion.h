// Structured datasets as domain meshes (private to the module, not
// wrapped; header-only, so that the cvt command line shares it).
//
// An image (vtkImageData), a rectilinear or a structured grid is read as
// the mesh of its cells, with its point data, so that a scalar volume or a
// picture is a domain and its scalars can be the density (the filters'
// DensityArrayName; linear in each tetrahedron or triangle, which is the
// trilinear/bilinear interpolation's own value at the grid points):
// - 3D cells (voxels, hexahedra) are cut into tetrahedra by
//   vtkDataSetTriangleFilter, whose split of structured cells matches
//   across shared faces: a vtkUnstructuredGrid, a volume domain;
// - 2D cells (pixels, quadrilaterals of a one-layer grid, in any plane)
//   are cut into triangles by each cell's own triangulation (they share
//   whole edges, so any diagonal conforms): a vtkPolyData, a planar domain.
// The result has five tetrahedra per voxel or two triangles per pixel and
// the restricted Voronoi cells are clipped by each of them: a large image
// is worth shrinking first (vtkImageShrink3D, vtkImageResample).
#ifndef vtkCVTGridConversion_h
#define vtkCVTGridConversion_h

#include "vtkCellArray.h"
#include "vtkCellTypes.h"
#include "vtkDataSet.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <string>

namespace vtkCVTGridConversion
{

/// Whether `input` is a dataset read through meshOf(): a vtkDataSet that
/// is neither a vtkPolyData nor a vtkUnstructuredGrid (an image, a
/// rectilinear, structured or explicit structured grid).
inline bool isGrid(vtkDataObject* input)
{
  return vtkDataSet::SafeDownCast(input) && !vtkPolyData::SafeDownCast(input) &&
    !vtkUnstructuredGrid::SafeDownCast(input);
}

/// The largest dimension of the grid's cells (-1 when it has none).
inline int cellDimension(vtkDataSet* grid)
{
  vtkNew<vtkCellTypes> types;
  grid->GetCellTypes(types);
  vtkNew<vtkGenericCell> cell;
  int dimension = -1;
  for (vtkIdType k = 0; k < types->GetNumberOfTypes(); ++k)
  {
    cell->SetCellType(types->GetCellType(k));
    dimension = std::max(dimension, cell->GetCellDimension());
  }
  return dimension;
}

/// The grid's 3D cells as tetrahedra (a vtkUnstructuredGrid) or its 2D
/// cells as triangles (a vtkPolyData), with its point data; nullptr and
/// `problem` saying why for a grid with no cells or only 0D/1D ones.
inline vtkSmartPointer<vtkPointSet> meshOf(vtkDataSet* grid, std::string& problem)
{
  const int dimension = grid ? cellDimension(grid) : -1;
  if (dimension < 2)
  {
    problem = std::string("the ") + (grid ? grid->GetClassName() : "grid") + " has " +
      (dimension < 0 ? std::string("no cells")
                     : "only " + std::to_string(dimension) + "D cells (a line of samples)") +
      ": a domain needs an area (2D cells) or a volume (3D cells)";
    return nullptr;
  }
  if (dimension == 3)
  {
    vtkNew<vtkDataSetTriangleFilter> split;
    split->SetInputData(grid);
    split->TetrahedraOnlyOn(); // a 3D grid's lower-dimensional cells bound nothing
    split->Update();
    vtkSmartPointer<vtkUnstructuredGrid> tetrahedra = vtkSmartPointer<vtkUnstructuredGrid>::New();
    tetrahedra->ShallowCopy(split->GetOutput());
    return tetrahedra;
  }
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(grid->GetNumberOfPoints());
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
  {
    points->SetPoint(i, grid->GetPoint(i));
  }
  vtkNew<vtkCellArray> triangles;
  vtkNew<vtkGenericCell> cell;
  vtkNew<vtkIdList> ids;
  vtkNew<vtkPoints> unused;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    grid->GetCell(c, cell);
    if (cell->GetCellDimension() != 2)
    {
      continue;
    }
    cell->Triangulate(0, ids, unused);
    for (vtkIdType k = 0; k + 2 < ids->GetNumberOfIds(); k += 3)
    {
      const vtkIdType triangle[3] = { ids->GetId(k), ids->GetId(k + 1), ids->GetId(k + 2) };
      triangles->InsertNextCell(3, triangle);
    }
  }
  vtkSmartPointer<vtkPolyData> mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->SetPoints(points);
  mesh->SetPolys(triangles);
  mesh->GetPointData()->ShallowCopy(grid->GetPointData());
  return mesh;
}

} // namespace vtkCVTGridConversion

#endif
