// vtkCVTFilter on bad volume input: open, non-manifold and self-intersecting
// surfaces, non-planar open polygons, degenerate tetrahedra, other cell
// types, sites outside, densities that cannot be placed. Every case gives an
// error naming the problem, empty outputs and a failed update, never a
// crash; the filter works again on good input.
#include "vtkCVTFilter.h"

#include "CVTFilterTestUtilities.h"
#include "CVTFilterVolumeUtilities.h"

#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkPointData.h"
#include "vtkTable.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <limits>

using namespace cvttest;

namespace
{

std::string lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// Updates `f`, expects failure with an error containing every one of
// `keywords` (case-insensitive), and empty outputs.
void expectFailure(vtkCVTFilter* f, std::initializer_list<const char*> keywords)
{
  vtkNew<ErrorObserver> errors;
  errors->observe(f);
  errors->observe(f->GetExecutive());
  EXPECT_EQ(f->GetExecutive()->Update(), 0) << "the update should fail";
  ASSERT_FALSE(errors->Errors.empty()) << "no error was reported";
  const std::string text = lower(errors->errorText());
  for (const char* k : keywords)
  {
    EXPECT_NE(text.find(lower(k)), std::string::npos)
      << "the error does not say '" << k << "':\n"
      << errors->errorText();
  }
  auto* cells = vtkDataSet::SafeDownCast(f->GetOutputDataObject(0));
  ASSERT_NE(cells, nullptr);
  EXPECT_EQ(cells->GetNumberOfCells(), 0);
  EXPECT_EQ(cells->GetNumberOfPoints(), 0);
  EXPECT_EQ(cells->GetFieldData()->GetNumberOfArrays(), 0);
  EXPECT_EQ(f->GetSitesOutput()->GetNumberOfPoints(), 0);
  EXPECT_EQ(f->GetHistoryOutput()->GetNumberOfRows(), 0);
}

vtkSmartPointer<vtkCVTFilter> filterFor(vtkDataObject* domain, vtkIdType sites = 10)
{
  auto f = vtkSmartPointer<vtkCVTFilter>::New();
  f->SetInputData(domain);
  f->SetNumberOfSites(sites);
  f->SetMaximumNumberOfIterations(3);
  return f;
}

vtkSmartPointer<vtkPolyData> pointsOnly(const std::vector<std::array<double, 3>>& xyz)
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> p;
  p->SetDataTypeToDouble();
  for (const auto& q : xyz)
  {
    p->InsertNextPoint(q.data());
  }
  pd->SetPoints(p);
  return pd;
}

// A tetrahedral mesh of the given tetrahedra (and cell types) on `xyz`.
vtkSmartPointer<vtkUnstructuredGrid> mesh(const std::vector<std::array<double, 3>>& xyz,
  const std::vector<std::vector<vtkIdType>>& cells, const std::vector<int>& types = {})
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> p;
  p->SetDataTypeToDouble();
  for (const auto& q : xyz)
  {
    p->InsertNextPoint(q.data());
  }
  grid->SetPoints(p);
  grid->Allocate(static_cast<vtkIdType>(cells.size()));
  for (std::size_t c = 0; c < cells.size(); ++c)
  {
    grid->InsertNextCell(types.empty() ? VTK_TETRA : types[c],
      static_cast<vtkIdType>(cells[c].size()), cells[c].data());
  }
  return grid;
}

const std::vector<std::array<double, 3>> cubeCorners = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 },
  { 1, 1, 0 }, { 0, 0, 1 }, { 1, 0, 1 }, { 0, 1, 1 }, { 1, 1, 1 } };

// A site grid as input 1.
vtkSmartPointer<vtkPolyData> sites(const std::vector<std::array<double, 3>>& xyz)
{
  return pointsOnly(xyz);
}

// The unit cube's surface as 12 outward triangles on 8 points.
vtkSmartPointer<vtkPolyData> triangulatedBoxSurface()
{
  vtkSmartPointer<vtkPolyData> quads = boxSurface();
  vtkNew<vtkCellArray> triangles;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < quads->GetNumberOfCells(); ++c)
  {
    quads->GetCellPoints(c, ids);
    const vtkIdType a[3] = { ids->GetId(0), ids->GetId(1), ids->GetId(2) };
    const vtkIdType b[3] = { ids->GetId(0), ids->GetId(2), ids->GetId(3) };
    triangles->InsertNextCell(3, a);
    triangles->InsertNextCell(3, b);
  }
  quads->SetPolys(triangles);
  return quads;
}

} // namespace

TEST(CVTFilterVolumeErrors, OpenSurface)
{
  // The cube without its top: not planar and not closed.
  vtkSmartPointer<vtkPolyData> box = boxSurface();
  vtkNew<vtkCellArray> five;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < 6; ++c)
  {
    if (c != 1)
    {
      box->GetCellPoints(c, ids);
      five->InsertNextCell(ids);
    }
  }
  box->SetPolys(five);
  expectFailure(filterFor(box), { "not planar", "closed surface", "only one polygon" });
}

// Neither planar nor closed: a clearly three-dimensional surface is told
// first why it is not closed, a slightly bent one first why it is not flat.
TEST(CVTFilterVolumeErrors, NeitherPlanarNorClosedLeadsWithTheLikelyIntent)
{
  const auto firstError = [](vtkPolyData* domain)
  {
    vtkSmartPointer<vtkCVTFilter> f = filterFor(domain);
    vtkNew<ErrorObserver> errors;
    errors->observe(f);
    errors->observe(f->GetExecutive());
    EXPECT_EQ(f->GetExecutive()->Update(), 0);
    return errors->errorText();
  };
  vtkSmartPointer<vtkPolyData> box = boxSurface();
  vtkNew<vtkCellArray> five;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 1; c < 6; ++c)
  {
    box->GetCellPoints(c, ids);
    five->InsertNextCell(ids);
  }
  box->SetPolys(five);
  const std::string open = firstError(box);
  ASSERT_NE(open.find("not planar"), std::string::npos) << open;
  EXPECT_LT(open.find("not a closed surface"), open.find("not planar")) << open;

  // Two triangles of the unit square, one corner lifted by 1e-4: off the
  // plane beyond the planar tolerance (1e-6 of the diagonal), flat to the eye.
  vtkNew<vtkPoints> points;
  points->InsertNextPoint(0, 0, 0);
  points->InsertNextPoint(1, 0, 0);
  points->InsertNextPoint(1, 1, 1e-4);
  points->InsertNextPoint(0, 1, 0);
  vtkNew<vtkCellArray> triangles;
  const vtkIdType t0[3] = { 0, 1, 2 }, t1[3] = { 0, 2, 3 };
  triangles->InsertNextCell(3, t0);
  triangles->InsertNextCell(3, t1);
  vtkNew<vtkPolyData> bent;
  bent->SetPoints(points);
  bent->SetPolys(triangles);
  const std::string flat = firstError(bent);
  ASSERT_NE(flat.find("closed surface"), std::string::npos) << flat;
  EXPECT_LT(flat.find("not planar"), flat.find("closed surface")) << flat;
}

TEST(CVTFilterVolumeErrors, SelfIntersectingSurface)
{
  // The triangulated cube with corner (1, 1, 1) pulled through the bottom to
  // (0.3, 0.3, -0.5): still closed and manifold, but the edge from (0, 0, 1)
  // now pierces the bottom face.
  vtkSmartPointer<vtkPolyData> box = triangulatedBoxSurface();
  box->GetPoints()->SetPoint(7, 0.3, 0.3, -0.5);
  expectFailure(filterFor(box), { "intersects itself" });
}

TEST(CVTFilterVolumeErrors, NonManifoldSurface)
{
  // Two cubes sharing the edge x = y = 1: every edge is shared, but that one
  // by four triangles.
  vtkSmartPointer<vtkPolyData> a = triangulatedBoxSurface();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> polys;
  for (int copy = 0; copy < 2; ++copy)
  {
    for (vtkIdType p = 0; p < 8; ++p)
    {
      double x[3];
      a->GetPoint(p, x);
      x[0] += copy;
      x[1] += copy;
      points->InsertNextPoint(x);
    }
    vtkNew<vtkIdList> ids;
    for (vtkIdType c = 0; c < a->GetNumberOfCells(); ++c)
    {
      a->GetCellPoints(c, ids);
      polys->InsertNextCell(3);
      for (int k = 0; k < 3; ++k)
      {
        polys->InsertCellPoint(ids->GetId(k) + 8 * copy);
      }
    }
  }
  vtkNew<vtkPolyData> two;
  two->SetPoints(points);
  two->SetPolys(polys);
  expectFailure(filterFor(two), { "manifold" });
}

TEST(CVTFilterVolumeErrors, DegenerateTetrahedron)
{
  // A good tetrahedron and a flat one (four coplanar points).
  vtkSmartPointer<vtkUnstructuredGrid> grid = mesh(
    { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 1, 0 } },
    { { 0, 1, 2, 3 }, { 0, 1, 4, 2 } });
  expectFailure(filterFor(grid), { "degenerate", "tetrahedron 1" });
}

TEST(CVTFilterVolumeErrors, OtherCellTypes)
{
  // Linear 3D cells are cut into tetrahedra (TestCVTFilterVolume); others,
  // here a quadratic tetrahedron after a boundary triangle, are named by id.
  std::vector<std::array<double, 3>> nodes = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 },
    { 0.5, 0, 0 }, { 0.5, 0.5, 0 }, { 0, 0.5, 0 }, { 0, 0, 0.5 }, { 0.5, 0, 0.5 }, { 0, 0.5, 0.5 } };
  vtkSmartPointer<vtkUnstructuredGrid> quadratic =
    mesh(nodes, { { 0, 1, 2 }, { 0, 1, 2, 3, 4, 5, 6, 7, 8, 9 } },
      { VTK_TRIANGLE, VTK_QUADRATIC_TETRA });
  expectFailure(filterFor(quadratic), { "linear 3D cells", "cell 1", "QuadraticTetra" });
  // Only lines and points: nothing bounds a volume.
  vtkSmartPointer<vtkUnstructuredGrid> wires =
    mesh(cubeCorners, { { 0 }, { 0, 1 }, { 1, 3 } }, { VTK_VERTEX, VTK_LINE, VTK_LINE });
  expectFailure(filterFor(wires), { "neither 3D cells", "only lines or points" });
}

TEST(CVTFilterVolumeErrors, DegenerateTetrahedronBesideBoundaryCells)
{
  // The Core numbers the tetrahedra without the lower-dimensional cells
  // before them; the message says so.
  vtkSmartPointer<vtkUnstructuredGrid> grid = mesh(
    { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 1, 0 } },
    { { 0, 1 }, { 0, 1, 2, 3 }, { 0, 1, 4, 2 } }, { VTK_LINE, VTK_TETRA, VTK_TETRA });
  expectFailure(filterFor(grid), { "degenerate", "tetrahedron 1", "among the 2 tetrahedra only",
                                   "1 lower-dimensional cells" });
}

TEST(CVTFilterVolumeErrors, EmptyTetrahedralMesh)
{
  vtkNew<vtkUnstructuredGrid> grid;
  expectFailure(filterFor(grid), { "empty" });
}

TEST(CVTFilterVolumeErrors, NonFiniteMeshPoint)
{
  vtkSmartPointer<vtkUnstructuredGrid> grid = mesh(
    { { 0, 0, 0 }, { 1, 0, 0 }, { 0, std::numeric_limits<double>::quiet_NaN(), 0 }, { 0, 0, 1 } },
    { { 0, 1, 2, 3 } });
  expectFailure(filterFor(grid), { "non-finite" });
}

TEST(CVTFilterVolumeErrors, SitesOutside)
{
  vtkSmartPointer<vtkCVTFilter> f = filterFor(boxSurface());
  f->SetInitialSitesData(sites({ { 0.5, 0.5, 0.5 }, { 0.2, 0.2, 1.2 } }));
  expectFailure(f, { "outside", "site 1" });
  // Two equal sites.
  vtkSmartPointer<vtkCVTFilter> g = filterFor(boxTetrahedra(2));
  g->SetInitialSitesData(sites({ { 0.5, 0.5, 0.5 }, { 0.5, 0.5, 0.5 } }));
  expectFailure(g, { "coincide" });
}

TEST(CVTFilterVolumeErrors, DensityArrayOnASurface)
{
  vtkSmartPointer<vtkPolyData> box = boxSurface();
  vtkNew<vtkDoubleArray> rho;
  rho->SetName("rho");
  for (int k = 0; k < 8; ++k)
  {
    rho->InsertNextValue(1.0 + k);
  }
  box->GetPointData()->AddArray(rho);
  vtkSmartPointer<vtkCVTFilter> f = filterFor(box);
  f->SetDensityArrayName("rho");
  expectFailure(f, { "tetrahedral mesh", "rho" });
}

TEST(CVTFilterVolumeErrors, BadDensityArrayOnTetrahedra)
{
  vtkSmartPointer<vtkUnstructuredGrid> grid = boxTetrahedra(1);
  vtkSmartPointer<vtkCVTFilter> f = filterFor(grid);
  f->SetDensityArrayName("rho");
  expectFailure(f, { "no point array named 'rho'" });
  vtkNew<vtkDoubleArray> rho;
  rho->SetName("rho");
  for (int k = 0; k < 8; ++k)
  {
    rho->InsertNextValue(k == 5 ? -1.0 : 1.0);
  }
  grid->GetPointData()->AddArray(rho);
  grid->Modified();
  expectFailure(f, { "> 0", "point 5" });
}

TEST(CVTFilterVolumeErrors, ZeroSites)
{
  expectFailure(filterFor(boxSurface(), 0), { "NumberOfSites" });
}

TEST(CVTFilterVolumeErrors, FilterRecoversAfterAnError)
{
  vtkSmartPointer<vtkPolyData> box = triangulatedBoxSurface();
  box->GetPoints()->SetPoint(7, 0.3, 0.3, -0.5);
  vtkSmartPointer<vtkCVTFilter> f = filterFor(box);
  expectFailure(f, { "intersects itself" });
  f->SetInputData(boxSurface());
  vtkNew<ErrorObserver> errors;
  errors->observe(f);
  errors->observe(f->GetExecutive());
  f->Update();
  EXPECT_TRUE(errors->Errors.empty()) << errors->errorText();
  auto* cells = vtkUnstructuredGrid::SafeDownCast(f->GetOutputDataObject(0));
  ASSERT_NE(cells, nullptr);
  EXPECT_EQ(cells->GetNumberOfCells(), 10);
  EXPECT_NEAR(sum(cells->GetCellData()->GetArray("Mass")), 1.0, 1e-12);
}
