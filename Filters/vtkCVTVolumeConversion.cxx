#include "vtkCVTVolumeConversion.h"
#include "vtkCVTFaceTriangulation.h"
#include "vtkCVTInputArrays.h"
#include "vtkCVTOutputArrays.h"

#include "Common/Errors.h"
#include "Sampling/RandomSitesInVolume.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkCellTypes.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkImplicitFunction.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <numeric>
#include <cmath>
#include <sstream>
#include <utility>

namespace vtkCVTVolumeConversion
{
using vtkCVTInputArrays::describe;
using vtkCVTInputArrays::pointOf;

namespace
{

// The input points the cells use, as Core vertices: the identity when every
// point is used, else the used ones in ascending order. `index` maps an
// input point id to its Core vertex.
void selectPoints(vtkPoints* points, const std::vector<char>& used, VolumeDomain& domain,
  std::vector<cvt::Point3>& vertices, std::vector<int>& index)
{
  const vtkIdType n = points->GetNumberOfPoints();
  const bool all = std::all_of(used.begin(), used.end(), [](char u) { return u != 0; });
  index.assign(static_cast<std::size_t>(n), -1);
  for (vtkIdType id = 0; id < n; ++id)
  {
    if (all || used[static_cast<std::size_t>(id)])
    {
      index[static_cast<std::size_t>(id)] = static_cast<int>(vertices.size());
      vertices.push_back(pointOf(points, id));
      domain.PointIds.push_back(id);
    }
  }
}

// For every point, the smallest id of a point with exactly the same
// coordinates: surfaces whose faces do not share points (vtkCubeSource,
// readers of per-face formats) still close up.
std::vector<vtkIdType> coincidentPoints(vtkPoints* points)
{
  const vtkIdType n = points ? points->GetNumberOfPoints() : 0;
  std::vector<std::pair<Eigen::Vector3d, vtkIdType>> sorted;
  sorted.reserve(static_cast<std::size_t>(n));
  for (vtkIdType id = 0; id < n; ++id)
  {
    sorted.emplace_back(pointOf(points, id), id);
  }
  const auto less = [](const std::pair<Eigen::Vector3d, vtkIdType>& a,
                      const std::pair<Eigen::Vector3d, vtkIdType>& b) {
    for (int k = 0; k < 3; ++k)
    {
      if (a.first[k] != b.first[k])
      {
        return a.first[k] < b.first[k];
      }
    }
    return a.second < b.second;
  };
  std::sort(sorted.begin(), sorted.end(), less);
  std::vector<vtkIdType> representative(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < sorted.size(); ++i)
  {
    const bool same = i > 0 && sorted[i].first == sorted[i - 1].first;
    representative[static_cast<std::size_t>(sorted[i].second)] =
      same ? representative[static_cast<std::size_t>(sorted[i - 1].second)] : sorted[i].second;
  }
  return representative;
}

void checkPointId(vtkIdType id, vtkIdType numberOfPoints, vtkIdType cell)
{
  if (id < 0 || id >= numberOfPoints)
  {
    throw cvt::InvalidDomainError("domain cell " + std::to_string(cell) + " refers to point " +
      std::to_string(id) + ", but there are only " + std::to_string(numberOfPoints) + " points");
  }
}

VolumeDomain convertSurface(vtkPolyData* input)
{
  const std::string open = whyNotClosed(input);
  if (!open.empty())
  {
    throw cvt::InvalidDomainError("a volume domain must be a closed surface: " + open);
  }
  vtkPoints* points = input->GetPoints();
  const vtkIdType numberOfPoints = input->GetNumberOfPoints();
  const std::vector<vtkIdType> same = coincidentPoints(points);
  std::vector<char> used(static_cast<std::size_t>(numberOfPoints), 0);
  auto it = vtk::TakeSmartPointer(input->GetPolys()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    vtkIdType n;
    const vtkIdType* ids;
    it->GetCurrentCell(n, ids);
    for (vtkIdType k = 0; k < n; ++k)
    {
      used[static_cast<std::size_t>(same[ids[k]])] = 1;
    }
  }
  VolumeDomain result;
  std::vector<cvt::Point3> vertices;
  std::vector<int> index;
  selectPoints(points, used, result, vertices, index);

  // Triangles as they are; other polygons triangulated
  // (vtkCVTFaceTriangulation: non-convex, non-planar, sliver corners).
  std::vector<cvt::Triangle> triangles;
  triangles.reserve(static_cast<std::size_t>(input->GetNumberOfPolys()));
  vtkCVTFaceTriangulation faces;
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    vtkIdType n;
    const vtkIdType* ids;
    it->GetCurrentCell(n, ids);
    if (n < 3)
    {
      throw cvt::InvalidDomainError("surface polygon " + std::to_string(it->GetCurrentCellId()) +
        " has " + std::to_string(n) + " points; a polygon needs at least 3");
    }
    const auto vertex = [&](vtkIdType id) { return index[static_cast<std::size_t>(same[id])]; };
    if (n == 3)
    {
      triangles.push_back({ vertex(ids[0]), vertex(ids[1]), vertex(ids[2]) });
      continue;
    }
    for (const std::array<int, 3>& t : faces.triangulate(points, ids, n, it->GetCurrentCellId()))
    {
      triangles.push_back({ vertex(ids[t[0]]), vertex(ids[t[1]]), vertex(ids[t[2]]) });
    }
  }
  result.Domain = std::make_unique<cvt::PolyhedronDomain>(
    cvt::PolyhedronDomain::fromSurface(vertices, triangles));
  return result;
}

// The cells of `input` of the given dimension (0 points, 1 lines, 2
// faces, 3 solids), by id.
std::vector<vtkIdType> cellsOfDimension(vtkUnstructuredGrid* input, int dimension)
{
  std::vector<vtkIdType> cells;
  vtkNew<vtkGenericCell> cell; // VTK 9.1 has no vtkCellTypes::GetDimension
  for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
  {
    input->GetCell(c, cell);
    if (cell->GetCellDimension() == dimension)
    {
      cells.push_back(c);
    }
  }
  return cells;
}

// The solid cells `solids` of `input`, which must be tetrahedra. Cells of
// lower dimension are not part of it: mesh generators (Gmsh, Netgen, ...)
// write their boundary triangles, edges and corner points beside the
// tetrahedra, and these bound or subdivide the solid without adding to it.
VolumeDomain convertTetrahedra(vtkUnstructuredGrid* input, const std::vector<vtkIdType>& solids)
{
  const vtkIdType numberOfPoints = input->GetNumberOfPoints();
  if (solids.empty() || numberOfPoints == 0)
  {
    throw cvt::InvalidDomainError("the domain is empty: a tetrahedral mesh needs VTK_TETRA cells");
  }
  std::vector<char> used(static_cast<std::size_t>(numberOfPoints), 0);
  for (vtkIdType c : solids)
  {
    const int type = input->GetCellType(c);
    if (type != VTK_TETRA)
    {
      std::ostringstream msg;
      msg << "a tetrahedral mesh domain may only have tetrahedra (VTK_TETRA) as 3D cells, but "
             "cell "
          << c << " is a " << vtkCellTypes::GetClassNameFromTypeId(type)
          << " (vtkDataSetTriangleFilter tetrahedralises other 3D cells)";
      throw cvt::InvalidDomainError(msg.str());
    }
    vtkIdType n;
    const vtkIdType* ids;
    input->GetCellPoints(c, n, ids);
    if (n != 4)
    {
      throw cvt::InvalidDomainError("tetrahedron " + std::to_string(c) + " has " +
        std::to_string(n) + " points instead of 4");
    }
    for (vtkIdType k = 0; k < n; ++k)
    {
      checkPointId(ids[k], numberOfPoints, c);
      used[static_cast<std::size_t>(ids[k])] = 1;
    }
  }
  VolumeDomain result;
  result.FromTetrahedra = true;
  std::vector<cvt::Point3> vertices;
  std::vector<int> index;
  selectPoints(input->GetPoints(), used, result, vertices, index);
  std::vector<cvt::Tetrahedron> tetrahedra(solids.size());
  for (std::size_t t = 0; t < solids.size(); ++t)
  {
    vtkIdType n;
    const vtkIdType* ids;
    input->GetCellPoints(solids[t], n, ids);
    for (int k = 0; k < 4; ++k)
    {
      tetrahedra[t][k] = index[static_cast<std::size_t>(ids[k])];
    }
  }
  const vtkIdType skipped = input->GetNumberOfCells() - static_cast<vtkIdType>(solids.size());
  try
  {
    result.Domain = std::make_unique<cvt::PolyhedronDomain>(
      cvt::PolyhedronDomain::fromTetrahedra(vertices, tetrahedra));
  }
  catch (const cvt::InvalidDomainError& e)
  {
    if (skipped == 0)
    {
      throw;
    }
    // The Core numbers the tetrahedra it was given; say how to find them.
    throw cvt::InvalidDomainError(std::string(e.what()) + " (tetrahedra numbered among the " +
      std::to_string(solids.size()) + " tetrahedra only, without the grid's " +
      std::to_string(skipped) + " lower-dimensional cells)");
  }
  return result;
}

bool allTetrahedra(vtkUnstructuredGrid* input, const std::vector<vtkIdType>& solids)
{
  return std::all_of(solids.begin(), solids.end(),
    [input](vtkIdType c) { return input->GetCellType(c) == VTK_TETRA; });
}

// The solid cells `solids` of `input` cut into tetrahedra on the same
// points, when all are linear (hexahedra, voxels, wedges, pyramids,
// pentagonal and hexagonal prisms, tetrahedra). vtkDataSetTriangleFilter's
// ordered triangulation splits each cell by its point ids, so the two cells
// beside a shared quadrilateral face split it along the same diagonal and
// the tetrahedra conform. Other 3D cells (quadratic, polyhedra) are named.
vtkSmartPointer<vtkUnstructuredGrid> tetrahedralise(
  vtkUnstructuredGrid* input, const std::vector<vtkIdType>& solids)
{
  auto cells = vtkSmartPointer<vtkUnstructuredGrid>::New();
  cells->SetPoints(input->GetPoints());
  cells->Allocate(static_cast<vtkIdType>(solids.size()));
  vtkNew<vtkIdList> ids;
  for (vtkIdType c : solids)
  {
    const int type = input->GetCellType(c);
    if (type != VTK_TETRA && type != VTK_HEXAHEDRON && type != VTK_VOXEL && type != VTK_WEDGE &&
      type != VTK_PYRAMID && type != VTK_PENTAGONAL_PRISM && type != VTK_HEXAGONAL_PRISM)
    {
      std::ostringstream msg;
      msg << "a volume mesh domain may only have linear 3D cells (tetrahedra, hexahedra, "
             "wedges, pyramids, prisms), but cell "
          << c << " is a " << vtkCellTypes::GetClassNameFromTypeId(type)
          << " (vtkDataSetTriangleFilter tetrahedralises other 3D cells)";
      throw cvt::InvalidDomainError(msg.str());
    }
    input->GetCellPoints(c, ids);
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      checkPointId(ids->GetId(k), input->GetNumberOfPoints(), c);
    }
    cells->InsertNextCell(type, ids);
  }
  vtkNew<vtkDataSetTriangleFilter> split;
  split->SetInputData(cells);
  split->TetrahedraOnlyOn();
  split->Update();
  vtkUnstructuredGrid* tetrahedra = split->GetOutput();
  if (tetrahedra->GetNumberOfPoints() != input->GetNumberOfPoints())
  {
    throw cvt::InvalidDomainError("the 3D cells could not be cut into tetrahedra on their own "
                                  "points");
  }
  // The same points: VolumeDomain::PointIds and a density array keep their ids.
  auto result = vtkSmartPointer<vtkUnstructuredGrid>::New();
  result->ShallowCopy(tetrahedra);
  return result;
}

// A grid without solid cells whose faces may close a surface: its 2D cells
// as a vtkPolyData on the same points (so point ids stay the grid's).
vtkSmartPointer<vtkPolyData> facesOf(vtkUnstructuredGrid* input, const std::vector<vtkIdType>& faces)
{
  auto surface = vtkSmartPointer<vtkPolyData>::New();
  surface->SetPoints(input->GetPoints());
  vtkNew<vtkCellArray> polygons;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c : faces)
  {
    const int type = input->GetCellType(c);
    if (type != VTK_TRIANGLE && type != VTK_QUAD && type != VTK_POLYGON)
    {
      std::ostringstream msg;
      msg << "a surface given as a vtkUnstructuredGrid may only have triangles, quads or "
             "polygons as 2D cells, but cell "
          << c << " is a " << vtkCellTypes::GetClassNameFromTypeId(type);
      throw cvt::InvalidDomainError(msg.str());
    }
    input->GetCellPoints(c, ids);
    polygons->InsertNextCell(ids);
  }
  surface->SetPolys(polygons);
  return surface;
}

} // namespace

std::string whyNotClosed(vtkPolyData* input)
{
  if (!input || input->GetNumberOfPolys() == 0)
  {
    return "it has no polygons";
  }
  if (input->GetNumberOfLines() > 0)
  {
    return "it has line cells";
  }
  if (input->GetNumberOfStrips() > 0)
  {
    return "it has triangle strips, which are not supported (apply vtkTriangleFilter)";
  }
  // Undirected edges between coincidence classes of points, sorted: an
  // edge listed once bounds one polygon.
  const vtkIdType numberOfPoints = input->GetNumberOfPoints();
  const std::vector<vtkIdType> same = coincidentPoints(input->GetPoints());
  std::vector<std::pair<vtkIdType, vtkIdType>> edges;
  auto it = vtk::TakeSmartPointer(input->GetPolys()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    vtkIdType n;
    const vtkIdType* ids;
    it->GetCurrentCell(n, ids);
    for (vtkIdType k = 0; k < n; ++k)
    {
      if (ids[k] < 0 || ids[k] >= numberOfPoints)
      {
        return "polygon " + std::to_string(it->GetCurrentCellId()) + " refers to point " +
          std::to_string(ids[k]) + ", but there are only " + std::to_string(numberOfPoints) +
          " points";
      }
    }
    for (vtkIdType k = 0; k < n; ++k)
    {
      const vtkIdType a = same[ids[k]], b = same[ids[(k + 1) % n]];
      if (a != b)
      {
        edges.emplace_back(std::min(a, b), std::max(a, b));
      }
    }
  }
  std::sort(edges.begin(), edges.end());
  std::size_t boundary = 0;
  std::pair<vtkIdType, vtkIdType> first;
  for (std::size_t i = 0; i < edges.size();)
  {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j] == edges[i])
    {
      ++j;
    }
    if (j - i == 1 && boundary++ == 0)
    {
      first = edges[i];
    }
    i = j;
  }
  if (boundary == 0)
  {
    return std::string();
  }
  std::ostringstream msg;
  msg << boundary << " edge(s) bound only one polygon (an open surface), the first is edge ("
      << first.first << ", " << first.second << ")";
  return msg.str();
}

VolumeDomain convertVolumeDomain(vtkDataObject* input)
{
  if (auto* grid = vtkUnstructuredGrid::SafeDownCast(input))
  {
    // The cells of the highest dimension are the domain: tetrahedra, else
    // faces closing a surface; lower-dimensional ones (a mesher's boundary
    // faces, edges, points) are left out.
    const std::vector<vtkIdType> solids = cellsOfDimension(grid, 3);
    if (!solids.empty() && !allTetrahedra(grid, solids))
    {
      vtkSmartPointer<vtkUnstructuredGrid> tetrahedra = tetrahedralise(grid, solids);
      std::vector<vtkIdType> all(static_cast<std::size_t>(tetrahedra->GetNumberOfCells()));
      std::iota(all.begin(), all.end(), vtkIdType(0));
      return convertTetrahedra(tetrahedra, all);
    }
    if (!solids.empty() || grid->GetNumberOfCells() == 0)
    {
      return convertTetrahedra(grid, solids);
    }
    const std::vector<vtkIdType> faces = cellsOfDimension(grid, 2);
    if (faces.empty())
    {
      throw cvt::InvalidDomainError("the domain grid has neither 3D cells (tetrahedra) nor 2D "
                                    "cells (a closed surface), only lines or points");
    }
    return convertSurface(facesOf(grid, faces));
  }
  if (auto* surface = vtkPolyData::SafeDownCast(input))
  {
    return convertSurface(surface);
  }
  throw cvt::InvalidDomainError(std::string("a volume domain must be a vtkPolyData (closed "
                                            "surface) or a vtkUnstructuredGrid (tetrahedra), got ") +
    (input ? input->GetClassName() : "nothing"));
}

cvt::Density convertVolumeDensity(vtkDataObject* input, const VolumeDomain& domain,
  const char* arrayName, vtkImplicitFunction* function, int subdivisions)
{
  const bool hasArray = arrayName && *arrayName;
  if (hasArray && function)
  {
    throw cvt::InvalidDensityError(
      "both DensityFunction and DensityArrayName are set; choose one density");
  }
  if (function)
  {
    return cvt::Density::function(
      [function](const Eigen::Vector3d& p) {
        double x[3] = { p.x(), p.y(), p.z() };
        return function->EvaluateFunction(x);
      },
      subdivisions, /*threadSafe=*/false);
  }
  if (!hasArray)
  {
    return cvt::Density();
  }
  if (!domain.FromTetrahedra)
  {
    throw cvt::InvalidDensityError(std::string("DensityArrayName '") + arrayName +
      "' needs a tetrahedral mesh domain: values at the vertices of a closed surface do not "
      "define the density inside it (give a vtkUnstructuredGrid of tetrahedra carrying the "
      "array, or a DensityFunction)");
  }
  vtkDataArray* values = vtkCVTInputArrays::densityArray(vtkPointSet::SafeDownCast(input), arrayName);
  // Core vertices are the mesh points (no Steiner points for user tetrahedra).
  const std::vector<cvt::Point3>& vertices = domain.Domain->vertices();
  if (vertices.size() != domain.PointIds.size())
  {
    throw cvt::InvalidDensityError("the density array cannot be placed on the domain's vertices");
  }
  std::vector<double> vertexValues;
  vertexValues.reserve(vertices.size());
  for (vtkIdType id : domain.PointIds)
  {
    vertexValues.push_back(vtkCVTInputArrays::densityValue(values, arrayName, id));
  }
  cvt::Density density = cvt::Density::piecewiseLinear(std::move(vertexValues));
  density.checkVertexCount(vertices.size());
  return density;
}

Eigen::VectorXd convertVolumeSites(vtkPointSet* sites, const VolumeDomain& domain)
{
  const vtkIdType n = vtkCVTInputArrays::initialSiteCount(sites);
  Eigen::VectorXd x(3 * n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    const Eigen::Vector3d p = vtkCVTInputArrays::initialSite(sites, i);
    x.segment<3>(3 * i) = p;
  }
  cvt::checkSitesInVolume(*domain.Domain, x);
  return x;
}

void fillPolyhedra(
  const std::vector<cvt::RestrictedVoronoi3D::CellPiece>& pieces, vtkUnstructuredGrid* cells)
{
  const vtkIdType n = static_cast<vtkIdType>(pieces.size());
  vtkIdType numberOfPoints = 0, faceStream = 0;
  for (const auto& piece : pieces)
  {
    numberOfPoints += static_cast<vtkIdType>(piece.Vertices.size());
    faceStream += 1;
    for (const auto& face : piece.Faces)
    {
      faceStream += 1 + static_cast<vtkIdType>(face.size());
    }
  }
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(numberOfPoints);
  vtkNew<vtkCellArray> connectivity;
  connectivity->AllocateExact(n, numberOfPoints);
  vtkNew<vtkUnsignedCharArray> types;
  types->SetNumberOfTuples(n);
  // The polyhedra's face streams: per cell (number of faces, then per face
  // its size and point ids), located by faceLocations.
  vtkNew<vtkIdTypeArray> faceLocations;
  faceLocations->SetNumberOfTuples(n);
  vtkNew<vtkIdTypeArray> faces;
  faces->SetNumberOfTuples(faceStream);

  vtkCVTOutputArrays::CellArrays arrays(n);

  vtkIdType nextPoint = 0, nextFace = 0;
  std::vector<vtkIdType> ids;
  for (vtkIdType c = 0; c < n; ++c)
  {
    const auto& piece = pieces[static_cast<std::size_t>(c)];
    const vtkIdType first = nextPoint;
    ids.clear();
    for (const cvt::Point3& p : piece.Vertices)
    {
      points->SetPoint(nextPoint, p.data());
      ids.push_back(nextPoint++);
    }
    connectivity->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
    types->SetValue(c, VTK_POLYHEDRON);
    faceLocations->SetValue(c, nextFace);
    faces->SetValue(nextFace++, static_cast<vtkIdType>(piece.Faces.size()));
    for (const auto& face : piece.Faces)
    {
      faces->SetValue(nextFace++, static_cast<vtkIdType>(face.size()));
      for (int v : face)
      {
        faces->SetValue(nextFace++, first + v);
      }
    }
    arrays.set(c, piece.Site, piece.Mass, piece.Centroid, piece.Energy);
  }
  cells->SetPoints(points);
  cells->SetCells(types, connectivity, faceLocations, faces);
  arrays.addTo(cells);
}

void fillVolumeSites(const Eigen::VectorXd& sites, const Eigen::VectorXd& masses,
  const Eigen::VectorXd& gradient, vtkPolyData* output)
{
  vtkCVTOutputArrays::fillSitePoints(
    static_cast<vtkIdType>(sites.size() / 3),
    [&](vtkIdType i) -> Eigen::Vector3d { return sites.segment<3>(3 * i); }, masses,
    [&](vtkIdType i) -> Eigen::Vector3d { return gradient.segment<3>(3 * i); }, output);
}

} // namespace vtkCVTVolumeConversion
