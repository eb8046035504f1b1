// Helpers of the volume vtkCVTFilter tests: volume domains as VTK data
// (box surfaces, tetrahedral boxes, the bunny), and independent checks of
// polyhedral output (divergence-theorem volumes, vtkCellValidator).
#ifndef CVTFilterVolumeUtilities_h
#define CVTFilterVolumeUtilities_h

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkCellValidator.h"
#include "vtkDataArray.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"

#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace cvttest
{

/// The surface of the box [lo, hi]^3 as 6 outward quads on 8 shared points.
inline vtkSmartPointer<vtkPolyData> boxSurface(double lo = 0.0, double hi = 1.0)
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (int k = 0; k < 8; ++k)
  {
    points->InsertNextPoint(k & 1 ? hi : lo, k & 2 ? hi : lo, k & 4 ? hi : lo);
  }
  vtkNew<vtkCellArray> polys;
  const vtkIdType quads[6][4] = { { 0, 2, 3, 1 }, { 4, 5, 7, 6 }, { 0, 1, 5, 4 }, { 2, 6, 7, 3 },
    { 0, 4, 6, 2 }, { 1, 3, 7, 5 } };
  for (const auto& q : quads)
  {
    polys->InsertNextCell(4, q);
  }
  pd->SetPoints(points);
  pd->SetPolys(polys);
  return pd;
}

/// A closed prism of height h over a planar pentagon with a sliver corner
/// (face 1 of libcgal-demo's double-torus-example.off: one corner almost
/// on the line through its neighbours, where VTK's ear cutting gives up):
/// the caps are the pentagons, the sides quads, all outward. `area` and
/// `volume` are set to its exact area and volume.
inline vtkSmartPointer<vtkPolyData> sliverPrism(double& area, double& volume, double h = 0.5)
{
  const double corners[5][3] = { { -2.08027, 1.27659, 2.23891 }, { -1.89394, 0.627623, 2.6022 },
    { -1.32934, 0.452132, 2.1346 }, { -1.35435, 0.467997, 2.14823 }, { -1.90141, 1.221, 2.09078 } };
  // Newell's vector area: its direction is the normal, its length the area.
  double normal[3] = { 0.0, 0.0, 0.0 };
  for (int k = 0; k < 5; ++k)
  {
    const double* p = corners[k];
    const double* q = corners[(k + 1) % 5];
    normal[0] += 0.5 * (p[1] * q[2] - p[2] * q[1]);
    normal[1] += 0.5 * (p[2] * q[0] - p[0] * q[2]);
    normal[2] += 0.5 * (p[0] * q[1] - p[1] * q[0]);
  }
  const double capArea = std::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
  // The pentagon is counter-clockwise about `normal`: it is the top cap
  // (outward) of a prism extruded along -normal.
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  double perimeter = 0.0;
  for (int level = 0; level < 2; ++level)
  {
    for (int k = 0; k < 5; ++k)
    {
      const double* p = corners[k];
      const double t = -h * level / capArea;
      points->InsertNextPoint(p[0] + t * normal[0], p[1] + t * normal[1], p[2] + t * normal[2]);
      if (level == 0)
      {
        const double* q = corners[(k + 1) % 5];
        perimeter += std::sqrt((q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]) +
          (q[2] - p[2]) * (q[2] - p[2]));
      }
    }
  }
  vtkNew<vtkCellArray> polys;
  const vtkIdType top[5] = { 0, 1, 2, 3, 4 }, bottom[5] = { 9, 8, 7, 6, 5 };
  polys->InsertNextCell(5, top);
  polys->InsertNextCell(5, bottom);
  for (vtkIdType k = 0; k < 5; ++k)
  {
    const vtkIdType side[4] = { k, k + 5, (k + 1) % 5 + 5, (k + 1) % 5 };
    polys->InsertNextCell(4, side);
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(points);
  pd->SetPolys(polys);
  area = 2.0 * capArea + perimeter * h;
  volume = capArea * h;
  return pd;
}

/// The box [0, 1]^3 cut into n^3 sub-cubes of 6 Kuhn tetrahedra each; with
/// `invertEveryOther` every second tetrahedron lists its vertices in
/// negative order (the filter must re-orient them).
inline vtkSmartPointer<vtkUnstructuredGrid> boxTetrahedra(int n, bool invertEveryOther = false)
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  auto index = [n](int i, int j, int k) { return static_cast<vtkIdType>((k * (n + 1) + j) * (n + 1) + i); };
  for (int k = 0; k <= n; ++k)
  {
    for (int j = 0; j <= n; ++j)
    {
      for (int i = 0; i <= n; ++i)
      {
        points->InsertNextPoint(double(i) / n, double(j) / n, double(k) / n);
      }
    }
  }
  grid->SetPoints(points);
  grid->Allocate(6 * n * n * n);
  int count = 0;
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        std::array<int, 3> axes = { 0, 1, 2 };
        do
        {
          int c[3] = { i, j, k };
          vtkIdType t[4];
          t[0] = index(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s)
          {
            ++c[axes[s]];
            t[s + 1] = index(c[0], c[1], c[2]);
          }
          if (invertEveryOther && count % 2 == 1)
          {
            std::swap(t[2], t[3]);
          }
          ++count;
          grid->InsertNextCell(VTK_TETRA, 4, t);
        } while (std::next_permutation(axes.begin(), axes.end()));
      }
    }
  }
  return grid;
}

/// A triangle OFF file (Testing/Data/bunny.off) as a vtkPolyData; empty on
/// a read error.
inline vtkSmartPointer<vtkPolyData> readOff(const std::string& path)
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  std::ifstream in(path);
  std::string header;
  std::size_t nv = 0, nf = 0, ne = 0;
  if (!(in >> header >> nv >> nf >> ne) || header != "OFF")
  {
    return pd;
  }
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (std::size_t v = 0; v < nv; ++v)
  {
    double p[3];
    in >> p[0] >> p[1] >> p[2];
    points->InsertNextPoint(p);
  }
  vtkNew<vtkCellArray> polys;
  for (std::size_t f = 0; f < nf; ++f)
  {
    vtkIdType n = 0, ids[3];
    in >> n >> ids[0] >> ids[1] >> ids[2];
    polys->InsertNextCell(3, ids);
  }
  if (in)
  {
    pd->SetPoints(points);
    pd->SetPolys(polys);
  }
  return pd;
}

/// Volume enclosed by a closed, consistently oriented polygon surface
/// (divergence theorem; absolute value).
inline double enclosedVolume(vtkPolyData* surface)
{
  double volume = 0.0;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < surface->GetNumberOfCells(); ++c)
  {
    surface->GetCellPoints(c, ids);
    double a[3];
    surface->GetPoint(ids->GetId(0), a);
    for (vtkIdType k = 1; k + 1 < ids->GetNumberOfIds(); ++k)
    {
      double b[3], d[3];
      surface->GetPoint(ids->GetId(k), b);
      surface->GetPoint(ids->GetId(k + 1), d);
      volume += a[0] * (b[1] * d[2] - b[2] * d[1]) - a[1] * (b[0] * d[2] - b[2] * d[0]) +
        a[2] * (b[0] * d[1] - b[1] * d[0]);
    }
  }
  return std::abs(volume) / 6.0;
}

/// Signed volume of polyhedron `cell` from its face stream (divergence
/// theorem): positive when the faces are oriented outward.
inline double polyhedronVolume(vtkUnstructuredGrid* grid, vtkIdType cell)
{
  vtkIdType nfaces;
  const vtkIdType* stream;
  grid->GetFaceStream(cell, nfaces, stream);
  double volume = 0.0;
  for (vtkIdType f = 0; f < nfaces; ++f)
  {
    const vtkIdType n = *stream++;
    double a[3];
    grid->GetPoint(stream[0], a);
    for (vtkIdType k = 1; k + 1 < n; ++k)
    {
      double b[3], d[3];
      grid->GetPoint(stream[k], b);
      grid->GetPoint(stream[k + 1], d);
      volume += a[0] * (b[1] * d[2] - b[2] * d[1]) - a[1] * (b[0] * d[2] - b[2] * d[0]) +
        a[2] * (b[0] * d[1] - b[1] * d[0]);
    }
    stream += n;
  }
  return volume / 6.0;
}

/// Moves points by a fixed rotation about (1, 2, 3)/|.| by 0.4 rad and a
/// shift, into general position: VTK 9.1's vtkPolyhedron::IsConvex (used by
/// vtkCellValidator) misjudges some convex polyhedra with faces exactly
/// parallel to the coordinate axes (the same cell passes after any small
/// rotation or a translation).
inline std::array<double, 3> generalPosition(const double p[3])
{
  const double a[3] = { 1.0 / std::sqrt(14.0), 2.0 / std::sqrt(14.0), 3.0 / std::sqrt(14.0) };
  const double c = std::cos(0.4), s = std::sin(0.4);
  const double dot = a[0] * p[0] + a[1] * p[1] + a[2] * p[2];
  const double cross[3] = { a[1] * p[2] - a[2] * p[1], a[2] * p[0] - a[0] * p[2],
    a[0] * p[1] - a[1] * p[0] };
  const double shift[3] = { 0.3, -0.2, 0.1 };
  std::array<double, 3> r;
  for (int k = 0; k < 3; ++k)
  {
    r[k] = p[k] * c + cross[k] * s + a[k] * dot * (1.0 - c) + shift[k];
  }
  return r;
}

inline void moveToGeneralPosition(vtkPoints* points)
{
  for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i)
  {
    double p[3];
    points->GetPoint(i, p);
    points->SetPoint(i, generalPosition(p).data());
  }
}

/// Independent checks of polyhedron `cell`: every edge used by exactly two
/// faces in opposite directions (closed, consistently oriented), and the
/// largest distance of a vertex outside the plane of a face (Newell normal;
/// 0 up to rounding for a convex polyhedron with outward faces). Returns
/// that distance, or +inf when the surface is not closed.
inline double convexityDefect(vtkUnstructuredGrid* grid, vtkIdType cell)
{
  vtkIdType nfaces;
  const vtkIdType* stream;
  grid->GetFaceStream(cell, nfaces, stream);
  std::map<std::pair<vtkIdType, vtkIdType>, int> edges;
  std::vector<std::vector<vtkIdType>> faces;
  for (vtkIdType f = 0; f < nfaces; ++f)
  {
    const vtkIdType n = *stream++;
    faces.emplace_back(stream, stream + n);
    for (vtkIdType k = 0; k < n; ++k)
    {
      ++edges[{ stream[k], stream[(k + 1) % n] }];
    }
    stream += n;
  }
  for (const auto& e : edges)
  {
    const auto back = edges.find({ e.first.second, e.first.first });
    if (e.second != 1 || back == edges.end() || back->second != 1)
    {
      return std::numeric_limits<double>::infinity();
    }
  }
  double worst = 0.0;
  for (const auto& face : faces)
  {
    double normal[3] = { 0, 0, 0 }, a[3], b[3];
    for (std::size_t k = 0; k < face.size(); ++k)
    {
      grid->GetPoint(face[k], a);
      grid->GetPoint(face[(k + 1) % face.size()], b);
      normal[0] += (a[1] - b[1]) * (a[2] + b[2]);
      normal[1] += (a[2] - b[2]) * (a[0] + b[0]);
      normal[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    const double length =
      std::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
    grid->GetPoint(face[0], a);
    for (const auto& other : faces)
    {
      for (vtkIdType v : other)
      {
        grid->GetPoint(v, b);
        worst = std::max(worst,
          (normal[0] * (b[0] - a[0]) + normal[1] * (b[1] - a[1]) + normal[2] * (b[2] - a[2])) /
            length);
      }
    }
  }
  return worst;
}

/// The vtkCellValidator state of every cell (0 = valid).
inline std::vector<int> validityStates(vtkUnstructuredGrid* grid)
{
  vtkNew<vtkCellValidator> validator;
  validator->SetInputData(grid);
  validator->Update();
  vtkDataArray* states =
    vtkDataSet::SafeDownCast(validator->GetOutput())->GetCellData()->GetArray("ValidityState");
  std::vector<int> result;
  for (vtkIdType c = 0; states && c < states->GetNumberOfTuples(); ++c)
  {
    result.push_back(static_cast<int>(states->GetTuple1(c)));
  }
  return result;
}

} // namespace cvttest

#endif
