// vtkCVTFilter on bad input: every case gives an error message naming the
// problem, empty outputs and a failed update, and never a crash; the filter
// works again once the input is fixed.
#include "vtkCVTFilter.h"

#include "CVTFilterTestUtilities.h"

#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkExecutive.h"
#include "vtkPointData.h"
#include "vtkSphere.h"
#include "vtkTable.h"
#include "vtkUnstructuredGrid.h"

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

// Updates `f`, expects failure with an error from the filter that contains
// one of `keywords` (case-insensitive), and empty outputs.
void expectFailure(vtkCVTFilter* f, std::initializer_list<const char*> keywords)
{
  vtkNew<ErrorObserver> errors;
  errors->observe(f);
  errors->observe(f->GetExecutive());
  const int ok = f->GetExecutive()->Update();
  EXPECT_EQ(ok, 0) << "the update should fail";
  ASSERT_FALSE(errors->Errors.empty()) << "no error was reported";
  const std::string text = lower(errors->errorText());
  bool named = false;
  for (const char* k : keywords)
  {
    named = named || text.find(lower(k)) != std::string::npos;
  }
  EXPECT_TRUE(named) << "the error does not name the problem:\n" << errors->errorText();

  auto* cells = vtkPolyData::SafeDownCast(f->GetOutputDataObject(0));
  if (cells) // null only when the input type itself was refused
  {
    EXPECT_EQ(cells->GetNumberOfCells(), 0);
    EXPECT_EQ(cells->GetNumberOfPoints(), 0);
    EXPECT_EQ(cells->GetFieldData()->GetNumberOfArrays(), 0);
    ASSERT_NE(f->GetSitesOutput(), nullptr);
    EXPECT_EQ(f->GetSitesOutput()->GetNumberOfPoints(), 0);
    ASSERT_NE(f->GetHistoryOutput(), nullptr);
    EXPECT_EQ(f->GetHistoryOutput()->GetNumberOfRows(), 0);
    EXPECT_EQ(f->GetHistoryOutput()->GetNumberOfColumns(), 0);
  }
}

vtkSmartPointer<vtkCVTFilter> filterFor(vtkPolyData* domain, vtkIdType sites = 10)
{
  auto f = vtkSmartPointer<vtkCVTFilter>::New();
  f->SetInputData(domain);
  f->SetNumberOfSites(sites);
  f->SetMaximumNumberOfIterations(5);
  return f;
}

vtkSmartPointer<vtkPolyData> points(const std::vector<std::array<double, 3>>& xyz)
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

} // namespace

TEST(CVTFilterErrors, EmptyPolyData)
{
  vtkNew<vtkPolyData> empty;
  expectFailure(filterFor(empty), { "empty" });
}

TEST(CVTFilterErrors, PointsWithoutCells)
{
  expectFailure(filterFor(points({ { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 } })), { "empty" });
}

TEST(CVTFilterErrors, ThreeCollinearPoints)
{
  expectFailure(filterFor(polygons({ { { 0, 0 }, { 1, 1 }, { 2, 2 } } })),
    { "area", "collinear", "degenerate" });
}

TEST(CVTFilterErrors, ThreeCollinearPointsInSpace)
{
  // Off the z = 0 plane, so the plane fit meets the degenerate case.
  expectFailure(filterFor(polygons({ { { 0, 0 }, { 1, 1 }, { 2, 2 } } }, inTiltedPlane)),
    { "area", "collinear", "degenerate", "planar" });
}

TEST(CVTFilterErrors, SelfIntersectingLoop)
{
  // The edge (4,3)-(1,-1) crosses the edge (0,0)-(4,0); the signed area is
  // not zero, so only the intersection check can catch it.
  expectFailure(
    filterFor(polygons({ { { 0, 0 }, { 4, 0 }, { 4, 3 }, { 1, -1 }, { 0, 3 } } })),
    { "intersect" });
}

TEST(CVTFilterErrors, NaNCoordinates)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expectFailure(filterFor(polygons({ { { 0, 0 }, { 1, nan }, { 1, 1 }, { 0, 1 } } })),
    { "non-finite" });
}

TEST(CVTFilterErrors, ZeroSites)
{
  expectFailure(filterFor(polygons({ square(0, 0, 1) }), 0), { "NumberOfSites" });
}

TEST(CVTFilterErrors, NegativeSites)
{
  expectFailure(filterFor(polygons({ square(0, 0, 1) }), -4), { "NumberOfSites" });
}

TEST(CVTFilterErrors, AbsurdNumberOfSites)
{
  expectFailure(filterFor(polygons({ square(0, 0, 1) }), 1000000000000LL), { "sites" });
}

TEST(CVTFilterErrors, DuplicateInitialSites)
{
  vtkSmartPointer<vtkCVTFilter> f = filterFor(polygons({ square(0, 0, 1) }));
  f->SetInitialSitesData(points({ { 0.2, 0.2, 0 }, { 0.7, 0.4, 0 }, { 0.2, 0.2, 0 } }));
  expectFailure(f, { "same", "duplicate", "coincid", "both at" });
}

TEST(CVTFilterErrors, InitialSitesOutside)
{
  vtkSmartPointer<vtkCVTFilter> f = filterFor(polygons({ square(0, 0, 1) }));
  f->SetInitialSitesData(points({ { 0.2, 0.2, 0 }, { 1.7, 0.4, 0 } }));
  expectFailure(f, { "outside" });
}

TEST(CVTFilterErrors, InitialSitesInAHole)
{
  vtkSmartPointer<vtkCVTFilter> f =
    filterFor(polygons({ square(0, 0, 3), square(1, 1, 1) }));
  f->SetInitialSitesData(points({ { 0.5, 0.5, 0 }, { 1.5, 1.5, 0 } }));
  expectFailure(f, { "outside" });
}

TEST(CVTFilterErrors, InitialSitesOffThePlane)
{
  vtkSmartPointer<vtkCVTFilter> f = filterFor(polygons({ square(0, 0, 1) }));
  f->SetInitialSitesData(points({ { 0.2, 0.2, 0 }, { 0.5, 0.5, 0.25 } }));
  expectFailure(f, { "plane" });
}

TEST(CVTFilterErrors, NoInitialSites)
{
  vtkSmartPointer<vtkCVTFilter> f = filterFor(polygons({ square(0, 0, 1) }));
  f->SetInitialSitesData(points({}));
  expectFailure(f, { "no points" });
}

TEST(CVTFilterErrors, NonFiniteInitialSite)
{
  vtkSmartPointer<vtkCVTFilter> f = filterFor(polygons({ square(0, 0, 1) }));
  f->SetInitialSitesData(points({ { 0.2, 0.2, 0 }, { HUGE_VAL, 0.5, 0 } }));
  expectFailure(f, { "non-finite" });
}

TEST(CVTFilterErrors, WrongDensityArrayName)
{
  vtkSmartPointer<vtkCVTFilter> f = filterFor(polygons({ square(0, 0, 1) }));
  f->SetDensityArrayName("nosuch");
  expectFailure(f, { "nosuch" });
}

TEST(CVTFilterErrors, NegativeDensityArrayValues)
{
  vtkSmartPointer<vtkPolyData> domain = polygons({ square(0, 0, 1) });
  vtkNew<vtkDoubleArray> rho;
  rho->SetName("rho");
  for (double v : { 1.0, 2.0, -0.5, 1.0 })
  {
    rho->InsertNextValue(v);
  }
  domain->GetPointData()->AddArray(rho);
  vtkSmartPointer<vtkCVTFilter> f = filterFor(domain);
  f->SetDensityArrayName("rho");
  expectFailure(f, { "> 0", "positive" });
}

TEST(CVTFilterErrors, DensityArrayWithTwoComponents)
{
  vtkSmartPointer<vtkPolyData> domain = polygons({ square(0, 0, 1) });
  vtkNew<vtkDoubleArray> rho;
  rho->SetName("rho");
  rho->SetNumberOfComponents(2);
  rho->SetNumberOfTuples(4);
  rho->Fill(1.0);
  domain->GetPointData()->AddArray(rho);
  vtkSmartPointer<vtkCVTFilter> f = filterFor(domain);
  f->SetDensityArrayName("rho");
  expectFailure(f, { "components" });
}

TEST(CVTFilterErrors, NegativeDensityFunction)
{
  vtkNew<vtkSphere> sphere; // |x|^2 - 0.25: negative near the origin
  sphere->SetRadius(0.5);
  vtkSmartPointer<vtkCVTFilter> f = filterFor(polygons({ square(-1, -1, 2) }));
  f->SetDensityFunction(sphere);
  expectFailure(f, { "density" });
}

TEST(CVTFilterErrors, BothDensities)
{
  vtkNew<vtkSphere> sphere;
  sphere->SetCenter(5, 5, 5);
  vtkSmartPointer<vtkCVTFilter> f = filterFor(polygons({ square(0, 0, 1) }));
  f->SetDensityFunction(sphere);
  f->SetDensityArrayName("rho");
  expectFailure(f, { "DensityFunction" });
}

TEST(CVTFilterErrors, NonPlanarDomain)
{
  vtkSmartPointer<vtkPolyData> domain = points(
    { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0.3 }, { 0, 1, 0 } });
  vtkNew<vtkCellArray> polys;
  const vtkIdType ids[4] = { 0, 1, 2, 3 };
  polys->InsertNextCell(4, ids);
  domain->SetPolys(polys);
  expectFailure(filterFor(domain), { "not planar" });
}

TEST(CVTFilterErrors, OpenPolyline)
{
  vtkSmartPointer<vtkPolyData> domain =
    points({ { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 } });
  vtkNew<vtkCellArray> lines;
  const vtkIdType ids[4] = { 0, 1, 2, 3 };
  lines->InsertNextCell(4, ids);
  domain->SetLines(lines);
  expectFailure(filterFor(domain), { "closed loops" });
}

TEST(CVTFilterErrors, HoleCrossingTheBoundary)
{
  expectFailure(filterFor(polygons({ square(0, 0, 1), square(0.5, 0.5, 1) })),
    { "intersect", "touch", "overlap", "cross" });
}

TEST(CVTFilterErrors, WrongInputType)
{
  vtkNew<vtkUnstructuredGrid> grid;
  vtkNew<vtkCVTFilter> f;
  f->SetInputData(grid);
  vtkNew<ErrorObserver> errors;
  errors->observe(f);
  errors->observe(f->GetExecutive());
  EXPECT_EQ(f->GetExecutive()->Update(), 0);
  EXPECT_FALSE(errors->Errors.empty());
}

TEST(CVTFilterErrors, FilterRecoversAfterAnError)
{
  vtkSmartPointer<vtkCVTFilter> f = filterFor(polygons({ { { 0, 0 }, { 1, 1 }, { 2, 2 } } }));
  expectFailure(f, { "area", "collinear", "degenerate" });
  f->SetInputData(polygons({ square(0, 0, 1) }));
  vtkNew<ErrorObserver> errors;
  errors->observe(f);
  errors->observe(f->GetExecutive());
  f->Update();
  EXPECT_TRUE(errors->Errors.empty()) << errors->errorText();
  EXPECT_EQ(f->GetSitesOutput()->GetNumberOfPoints(), 10);
  EXPECT_NEAR(sum(vtkPolyData::SafeDownCast(f->GetOutputDataObject(0))
                    ->GetCellData()
                    ->GetArray("Mass")),
    1.0, 1e-12);
}

TEST(CVTFilterErrors, CellReferringToAMissingPoint)
{
  vtkSmartPointer<vtkPolyData> domain = points({ { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 } });
  vtkNew<vtkCellArray> polys;
  const vtkIdType ids[4] = { 0, 1, 2, 7 };
  polys->InsertNextCell(4, ids);
  domain->SetPolys(polys);
  expectFailure(filterFor(domain), { "point 7" });
}

TEST(CVTFilterErrors, PolygonMeshWithALineOffItsEdges)
{
  // Two triangles of a square mesh and a line that is no edge of theirs
  // (a loop of its own, or a mistake): refused, naming the line.
  vtkSmartPointer<vtkPolyData> domain =
    points({ { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0.5, 0.2, 0 } });
  vtkNew<vtkCellArray> polys, lines;
  const vtkIdType t1[3] = { 0, 1, 2 }, t2[3] = { 0, 2, 3 }, line[3] = { 0, 1, 4 };
  polys->InsertNextCell(3, t1);
  polys->InsertNextCell(3, t2);
  lines->InsertNextCell(3, line);
  domain->SetPolys(polys);
  domain->SetLines(lines);
  expectFailure(filterFor(domain), { "segment (1, 4) is not an edge of the mesh" });
}
