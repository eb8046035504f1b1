// vtkCVTFilter end to end: the outputs' arrays and sizes, the partition
// (sum of Mass = integral of rho), agreement between outputs, exact CVT
// configurations, domains in tilted planes, holes, meshes, densities,
// progress and abort, determinism.
#include "vtkCVTFilter.h"

#include "CVTFilterTestUtilities.h"

#include "vtkCallbackCommand.h"
#include "vtkExecutive.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkIntArray.h"
#include "vtkPointData.h"
#include "vtkSphere.h"
#include "vtkStringArray.h"
#include "vtkTable.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

using namespace cvttest;

namespace
{

vtkPolyData* cellsOf(vtkCVTFilter* f)
{
  return vtkPolyData::SafeDownCast(f->GetOutputDataObject(0));
}

double fieldNumber(vtkPolyData* cells, const char* name)
{
  vtkDataArray* a = cells->GetFieldData()->GetArray(name);
  EXPECT_NE(a, nullptr) << "no field data " << name;
  return a ? a->GetTuple1(0) : NAN;
}

std::string fieldString(vtkPolyData* cells, const char* name)
{
  auto* a = vtkStringArray::SafeDownCast(cells->GetFieldData()->GetAbstractArray(name));
  EXPECT_NE(a, nullptr) << "no string field data " << name;
  return a ? a->GetValue(0) : std::string();
}

// Runs the filter; fails the test on any error message.
void run(vtkCVTFilter* f)
{
  vtkNew<ErrorObserver> errors;
  errors->observe(f);
  errors->observe(f->GetExecutive());
  f->Update();
  ASSERT_TRUE(errors->Errors.empty()) << errors->errorText();
}

// The checks every successful run must pass, for a domain of measure `mass`
// (the integral of rho) with n sites.
void checkConsistentOutputs(vtkCVTFilter* f, vtkIdType n, double mass, double tolerance = 1e-10)
{
  vtkPolyData* cells = cellsOf(f);
  vtkPolyData* sites = f->GetSitesOutput();
  vtkTable* history = f->GetHistoryOutput();
  ASSERT_TRUE(cells && sites && history);

  // Cells: one polygon per piece, at least one piece per site.
  vtkCellData* cd = cells->GetCellData();
  auto* siteId = vtkIdTypeArray::SafeDownCast(cd->GetArray("SiteId"));
  auto* cellMass = vtkDoubleArray::SafeDownCast(cd->GetArray("Mass"));
  auto* centroid = vtkDoubleArray::SafeDownCast(cd->GetArray("Centroid"));
  auto* energy = vtkDoubleArray::SafeDownCast(cd->GetArray("Energy"));
  ASSERT_TRUE(siteId && cellMass && centroid && energy);
  const vtkIdType pieces = cells->GetNumberOfCells();
  EXPECT_EQ(cells->GetNumberOfPolys(), pieces);
  EXPECT_GE(pieces, n);
  EXPECT_EQ(siteId->GetNumberOfTuples(), pieces);
  EXPECT_EQ(cellMass->GetNumberOfTuples(), pieces);
  EXPECT_EQ(centroid->GetNumberOfComponents(), 3);
  EXPECT_EQ(centroid->GetNumberOfTuples(), pieces);
  EXPECT_EQ(energy->GetNumberOfTuples(), pieces);
  std::set<vtkIdType> seen;
  std::map<vtkIdType, double> massBySite;
  for (vtkIdType c = 0; c < pieces; ++c)
  {
    const vtkIdType s = siteId->GetValue(c);
    ASSERT_GE(s, 0);
    ASSERT_LT(s, n);
    seen.insert(s);
    massBySite[s] += cellMass->GetValue(c);
    EXPECT_GT(cellMass->GetValue(c), 0.0);
    EXPECT_GE(energy->GetValue(c), 0.0);
  }
  EXPECT_EQ(static_cast<vtkIdType>(seen.size()), n) << "a site has no cell";
  EXPECT_NEAR(sum(cellMass), mass, tolerance * mass);

  // Sites: n vertices with Mass (the sum over the site's pieces) and Gradient.
  EXPECT_EQ(sites->GetNumberOfPoints(), n);
  EXPECT_EQ(sites->GetNumberOfVerts(), n);
  auto* siteMass = vtkDoubleArray::SafeDownCast(sites->GetPointData()->GetArray("Mass"));
  auto* gradient = vtkDoubleArray::SafeDownCast(sites->GetPointData()->GetArray("Gradient"));
  ASSERT_TRUE(siteMass && gradient);
  EXPECT_EQ(siteMass->GetNumberOfTuples(), n);
  EXPECT_EQ(gradient->GetNumberOfComponents(), 3);
  EXPECT_EQ(gradient->GetNumberOfTuples(), n);
  double gradientNorm2 = 0.0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    EXPECT_NEAR(siteMass->GetValue(i), massBySite[i], 1e-12 * mass);
    double g[3];
    gradient->GetTuple(i, g);
    gradientNorm2 += g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
  }
  EXPECT_NEAR(sum(siteMass), mass, tolerance * mass);

  // Field data: the final state.
  EXPECT_NEAR(fieldNumber(cells, "Energy"), sum(energy), 1e-10 * sum(energy));
  EXPECT_NEAR(fieldNumber(cells, "GradientNorm"), std::sqrt(gradientNorm2),
    1e-10 * std::sqrt(gradientNorm2) + 1e-300);
  const int iterations = static_cast<int>(fieldNumber(cells, "Iterations"));
  EXPECT_GE(iterations, 0);
  EXPECT_LE(iterations, f->GetMaximumNumberOfIterations());
  EXPECT_GE(fieldNumber(cells, "Evaluations"), 1.0);
  EXPECT_FALSE(fieldString(cells, "StopReason").empty());
  EXPECT_FALSE(fieldString(cells, "StopMessage").empty());
  EXPECT_FALSE(fieldString(cells, "Optimizer").empty());

  // History: one row per iteration, row 0 the start.
  ASSERT_EQ(history->GetNumberOfColumns(), 5);
  const char* columns[] = { "Iteration", "Energy", "GradientNorm", "Evaluations", "Seconds" };
  for (int k = 0; k < 5; ++k)
  {
    EXPECT_STREQ(history->GetColumnName(k), columns[k]);
  }
  ASSERT_EQ(history->GetNumberOfRows(), iterations + 1);
  for (vtkIdType r = 0; r <= iterations; ++r)
  {
    EXPECT_EQ(history->GetValueByName(r, "Iteration").ToInt(), r);
  }
  // The last row is the state of the outputs.
  EXPECT_NEAR(history->GetValueByName(iterations, "Energy").ToDouble(),
    fieldNumber(cells, "Energy"), 1e-10 * fieldNumber(cells, "Energy"));
}

double sumCellArray(vtkCVTFilter* f, const char* name)
{
  return sum(cellsOf(f)->GetCellData()->GetArray(name));
}

} // namespace

TEST(CVTFilter, UnitSquareOutputsAreConsistent)
{
  vtkNew<vtkCVTFilter> f;
  f->SetInputData(polygons({ square(0, 0, 1) }));
  f->SetNumberOfSites(50);
  f->SetMaximumNumberOfIterations(30);
  run(f);
  checkConsistentOutputs(f, 50, 1.0);

  // Convex domain: one piece per site, and Gradient = 2 m (x - c).
  vtkPolyData* cells = cellsOf(f);
  ASSERT_EQ(cells->GetNumberOfCells(), 50);
  auto* siteId = vtkIdTypeArray::SafeDownCast(cells->GetCellData()->GetArray("SiteId"));
  vtkDataArray* centroid = cells->GetCellData()->GetArray("Centroid");
  vtkDataArray* mass = cells->GetCellData()->GetArray("Mass");
  vtkPolyData* sites = f->GetSitesOutput();
  vtkDataArray* gradient = sites->GetPointData()->GetArray("Gradient");
  for (vtkIdType c = 0; c < 50; ++c)
  {
    const vtkIdType s = siteId->GetValue(c);
    double x[3], cc[3], g[3];
    sites->GetPoint(s, x);
    centroid->GetTuple(c, cc);
    gradient->GetTuple(s, g);
    const double m = mass->GetTuple1(c);
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_NEAR(g[k], 2.0 * m * (x[k] - cc[k]), 1e-12);
    }
    // The polygon's own area is its mass (rho = 1).
    EXPECT_NEAR(polygonArea(cells, c), m, 1e-12);
  }
}

TEST(CVTFilter, GridOfSitesIsAnExactCVT)
{
  // k x k sites at the cell centres of the square: F = A^2 / (6 n), grad F = 0.
  const int k = 4;
  const double size = 2.0, area = size * size;
  vtkNew<vtkCVTFilter> f;
  f->SetInputData(polygons({ square(0, 0, size) }));
  f->SetInitialSitesData(gridSites(k, size));
  f->SetMaximumNumberOfIterations(0);
  run(f);
  checkConsistentOutputs(f, k * k, area);
  vtkPolyData* cells = cellsOf(f);
  EXPECT_NEAR(fieldNumber(cells, "Energy"), area * area / (6.0 * k * k), 1e-14);
  EXPECT_LT(fieldNumber(cells, "GradientNorm"), 1e-13);
  for (vtkIdType c = 0; c < cells->GetNumberOfCells(); ++c)
  {
    EXPECT_NEAR(cells->GetCellData()->GetArray("Mass")->GetTuple1(c), area / (k * k), 1e-14);
  }
}

TEST(CVTFilter, LBFGSAndLloydLeaveTheGridInPlace)
{
  for (int method : { vtkCVTFilter::LBFGS, vtkCVTFilter::LLOYD })
  {
    vtkNew<vtkCVTFilter> f;
    f->SetMethod(method);
    f->SetInputData(polygons({ square(0, 0, 1) }));
    vtkSmartPointer<vtkPolyData> grid = gridSites(5, 1.0);
    f->SetInitialSitesData(grid);
    f->SetMaximumNumberOfIterations(20);
    run(f);
    EXPECT_EQ(fieldString(cellsOf(f), "StopReason"), "gradient tolerance reached")
      << f->GetMethodAsString();
    for (vtkIdType i = 0; i < 25; ++i)
    {
      double a[3], b[3];
      grid->GetPoint(i, a);
      f->GetSitesOutput()->GetPoint(i, b);
      EXPECT_NEAR(a[0], b[0], 1e-12);
      EXPECT_NEAR(a[1], b[1], 1e-12);
    }
  }
}

TEST(CVTFilter, LBFGSConvergesOnASmallProblem)
{
  vtkNew<vtkCVTFilter> f;
  f->SetInputData(polygons({ square(-1, -1, 2) }));
  f->SetNumberOfSites(30);
  f->SetRandomSeed(3);
  f->SetGradientTolerance(1e-6);
  run(f);
  vtkPolyData* cells = cellsOf(f);
  EXPECT_EQ(fieldString(cells, "StopReason"), "gradient tolerance reached");
  EXPECT_LE(fieldNumber(cells, "GradientNorm"), 1e-6);
  EXPECT_STREQ(fieldString(cells, "Optimizer").c_str(), "L-BFGS(7)");
  // The energy went down from the random start.
  vtkTable* h = f->GetHistoryOutput();
  EXPECT_LT(h->GetValueByName(h->GetNumberOfRows() - 1, "Energy").ToDouble(),
    h->GetValueByName(0, "Energy").ToDouble());
  checkConsistentOutputs(f, 30, 4.0);
}

TEST(CVTFilter, TiltedPlaneGivesTheSameCVT)
{
  // The exact grid CVT moved rigidly into a tilted plane: same energy, the
  // outputs lie in that plane, centroids = sites.
  const int k = 3;
  vtkNew<vtkCVTFilter> f;
  f->SetInputData(polygons({ square(0, 0, 1) }, inTiltedPlane));
  vtkSmartPointer<vtkPolyData> grid = gridSites(k, 1.0, inTiltedPlane);
  f->SetInitialSitesData(grid);
  f->SetMaximumNumberOfIterations(0);
  run(f);
  checkConsistentOutputs(f, k * k, 1.0);
  vtkPolyData* cells = cellsOf(f);
  EXPECT_NEAR(fieldNumber(cells, "Energy"), 1.0 / (6.0 * k * k), 1e-13);
  EXPECT_LT(fieldNumber(cells, "GradientNorm"), 1e-12);

  // The plane of the input: through inTiltedPlane(0,0), spanned by the images
  // of the unit vectors.
  const auto o = inTiltedPlane({ 0, 0 }), ex = inTiltedPlane({ 1, 0 }), ey = inTiltedPlane({ 0, 1 });
  const double u[3] = { ex[0] - o[0], ex[1] - o[1], ex[2] - o[2] };
  const double v[3] = { ey[0] - o[0], ey[1] - o[1], ey[2] - o[2] };
  const double n[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
    u[0] * v[1] - u[1] * v[0] };
  auto offPlane = [&](const double p[3]) {
    return std::abs((p[0] - o[0]) * n[0] + (p[1] - o[1]) * n[1] + (p[2] - o[2]) * n[2]);
  };
  for (vtkIdType i = 0; i < cells->GetNumberOfPoints(); ++i)
  {
    double p[3];
    cells->GetPoint(i, p);
    EXPECT_LT(offPlane(p), 1e-12);
  }
  vtkPolyData* sites = f->GetSitesOutput();
  vtkDataArray* centroid = cells->GetCellData()->GetArray("Centroid");
  vtkDataArray* siteId = cells->GetCellData()->GetArray("SiteId");
  for (vtkIdType c = 0; c < cells->GetNumberOfCells(); ++c)
  {
    double x[3], cc[3];
    sites->GetPoint(static_cast<vtkIdType>(siteId->GetTuple1(c)), x);
    centroid->GetTuple(c, cc);
    for (int d = 0; d < 3; ++d)
    {
      EXPECT_NEAR(x[d], cc[d], 1e-12);
    }
  }
  for (vtkIdType i = 0; i < k * k; ++i)
  {
    double a[3], b[3];
    grid->GetPoint(i, a);
    sites->GetPoint(i, b);
    for (int d = 0; d < 3; ++d)
    {
      EXPECT_NEAR(a[d], b[d], 1e-12);
    }
  }
}

TEST(CVTFilter, TiltedPlaneRandomSites)
{
  vtkNew<vtkCVTFilter> f;
  f->SetInputData(polygons({ square(0, 0, 3) }, inTiltedPlane));
  f->SetNumberOfSites(40);
  f->SetMaximumNumberOfIterations(20);
  run(f);
  checkConsistentOutputs(f, 40, 9.0);
}

TEST(CVTFilter, HolesAreExcluded)
{
  // [0,4]^2 minus the holes [0.5,1.5]^2 and [2,3.5]x[2,3.5]: area 16 - 1 - 2.25.
  const std::vector<Loop> loops = { square(0, 0, 4), square(0.5, 0.5, 1.0),
    square(2.0, 2.0, 1.5) };
  const double area = 16.0 - 1.0 - 2.25;
  vtkNew<vtkCVTFilter> f;
  f->SetInputData(polygons(loops));
  f->SetNumberOfSites(60);
  f->SetMaximumNumberOfIterations(25);
  run(f);
  checkConsistentOutputs(f, 60, area);
  // No cell vertex lies strictly inside a hole, and no site does.
  auto inHole = [](const double p[3]) {
    const bool a = p[0] > 0.5 + 1e-9 && p[0] < 1.5 - 1e-9 && p[1] > 0.5 + 1e-9 && p[1] < 1.5 - 1e-9;
    const bool b = p[0] > 2.0 + 1e-9 && p[0] < 3.5 - 1e-9 && p[1] > 2.0 + 1e-9 && p[1] < 3.5 - 1e-9;
    return a || b;
  };
  vtkPolyData* cells = cellsOf(f);
  for (vtkIdType i = 0; i < cells->GetNumberOfPoints(); ++i)
  {
    double p[3];
    cells->GetPoint(i, p);
    EXPECT_FALSE(inHole(p)) << p[0] << " " << p[1];
  }
  for (vtkIdType i = 0; i < 60; ++i)
  {
    double p[3];
    f->GetSitesOutput()->GetPoint(i, p);
    EXPECT_FALSE(inHole(p)) << p[0] << " " << p[1];
  }
  // The sum of the polygons' own areas is the domain's area as well.
  double polygonsArea = 0.0;
  for (vtkIdType c = 0; c < cells->GetNumberOfCells(); ++c)
  {
    polygonsArea += polygonArea(cells, c);
  }
  EXPECT_NEAR(polygonsArea, area, 1e-10);
}

TEST(CVTFilter, LoopsAsPolylinesAndSegmentsGiveTheSameResult)
{
  const std::vector<Loop> loops = { square(0, 0, 2), square(0.5, 0.5, 1.0) };
  double energies[3];
  int k = 0;
  for (vtkSmartPointer<vtkPolyData> domain : { polygons(loops), polylines(loops), segments(loops) })
  {
    vtkNew<vtkCVTFilter> f;
    f->SetInputData(domain);
    f->SetNumberOfSites(20);
    f->SetMaximumNumberOfIterations(10);
    run(f);
    checkConsistentOutputs(f, 20, 3.0);
    energies[k++] = fieldNumber(cellsOf(f), "Energy");
  }
  // Polygons and closed polylines give the same loops in the same order:
  // the same sites, the same result. (The segments' loops may start and run
  // differently, which can change the domain triangulation the sampler uses.)
  EXPECT_EQ(energies[1], energies[0]);
  EXPECT_GT(energies[2], 0.0);
}

namespace
{
// [0,1]^2 as a triangle mesh of m x m squares, each split in two, with the
// point array "rho" = 1 + x (linear: exact on every triangulation).
vtkSmartPointer<vtkPolyData> squareMesh(int m)
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkDoubleArray> rho;
  rho->SetName("rho");
  for (int j = 0; j <= m; ++j)
  {
    for (int i = 0; i <= m; ++i)
    {
      const double x = static_cast<double>(i) / m, y = static_cast<double>(j) / m;
      points->InsertNextPoint(x, y, 0.0);
      rho->InsertNextValue(1.0 + x);
    }
  }
  vtkNew<vtkCellArray> tris;
  for (int j = 0; j < m; ++j)
  {
    for (int i = 0; i < m; ++i)
    {
      const vtkIdType a = j * (m + 1) + i, b = a + 1, c = a + m + 1, d = c + 1;
      const vtkIdType t1[3] = { a, b, d }, t2[3] = { a, d, c };
      tris->InsertNextCell(3, t1);
      tris->InsertNextCell(3, t2);
    }
  }
  pd->SetPoints(points);
  pd->SetPolys(tris);
  pd->GetPointData()->AddArray(rho);
  return pd;
}
} // namespace

TEST(CVTFilter, TriangleMeshDomain)
{
  vtkNew<vtkCVTFilter> f;
  f->SetInputData(squareMesh(6));
  f->SetNumberOfSites(25);
  f->SetMaximumNumberOfIterations(10);
  run(f);
  checkConsistentOutputs(f, 25, 1.0);
}

// A mesher's 2D mesh (Gmsh's VTK export) carries its boundary curves as
// lines and its corners as vertices beside the triangles: they lie on the
// mesh's edges, so the domain and the CVT are those of the triangles alone,
// with or without a density array.
TEST(CVTFilter, TriangleMeshWithItsBoundaryLinesIsTheSameDomain)
{
  const int m = 4;
  vtkSmartPointer<vtkPolyData> plain = squareMesh(m);
  auto annotated = vtkSmartPointer<vtkPolyData>::New();
  annotated->DeepCopy(plain);
  vtkNew<vtkCellArray> lines, verts;
  std::vector<vtkIdType> bottom; // the bottom side as one polyline
  for (int i = 0; i <= m; ++i)
  {
    bottom.push_back(i);
  }
  lines->InsertNextCell(static_cast<vtkIdType>(bottom.size()), bottom.data());
  const vtkIdType diagonal[2] = { 0, m + 2 }, corner[1] = { 0 }; // an inner edge, a corner
  lines->InsertNextCell(2, diagonal);
  verts->InsertNextCell(1, corner);
  annotated->SetLines(lines);
  annotated->SetVerts(verts);
  for (const char* density : { "", "rho" })
  {
    vtkNew<vtkCVTFilter> a, b;
    for (vtkCVTFilter* f : { a.Get(), b.Get() })
    {
      f->SetNumberOfSites(12);
      f->SetMaximumNumberOfIterations(10);
      f->SetDensityArrayName(density);
    }
    a->SetInputData(plain);
    b->SetInputData(annotated);
    run(a);
    run(b);
    checkConsistentOutputs(b, 12, *density ? 1.5 : 1.0);
    EXPECT_EQ(fieldNumber(cellsOf(a), "Energy"), fieldNumber(cellsOf(b), "Energy")) << density;
  }
}

TEST(CVTFilter, DensityArrayOnATriangleMesh)
{
  // rho = 1 + x on [0,1]^2: total mass 1.5 exactly.
  vtkNew<vtkCVTFilter> f;
  f->SetInputData(squareMesh(5));
  f->SetDensityArrayName("rho");
  f->SetNumberOfSites(25);
  f->SetMaximumNumberOfIterations(15);
  run(f);
  checkConsistentOutputs(f, 25, 1.5);
  // The cells' areas still add up to 1; the masses weigh them by rho.
  double area = 0.0;
  for (vtkIdType c = 0; c < cellsOf(f)->GetNumberOfCells(); ++c)
  {
    area += polygonArea(cellsOf(f), c);
  }
  EXPECT_NEAR(area, 1.0, 1e-10);
}

TEST(CVTFilter, DensityArrayOnPolygonVertices)
{
  // rho = 1 + x + y at the corners of the unit square: linear, so any
  // triangulation of the square interpolates it exactly: mass 2.
  vtkSmartPointer<vtkPolyData> domain = polygons({ square(0, 0, 1) });
  vtkNew<vtkDoubleArray> rho;
  rho->SetName("rho");
  for (vtkIdType i = 0; i < domain->GetNumberOfPoints(); ++i)
  {
    double p[3];
    domain->GetPoint(i, p);
    rho->InsertNextValue(1.0 + p[0] + p[1]);
  }
  domain->GetPointData()->AddArray(rho);
  vtkNew<vtkCVTFilter> f;
  f->SetInputData(domain);
  f->SetDensityArrayName("rho");
  f->SetNumberOfSites(16);
  f->SetMaximumNumberOfIterations(10);
  run(f);
  checkConsistentOutputs(f, 16, 2.0);
}

TEST(CVTFilter, DensityFunction)
{
  // rho(x) = |x - (-1, 0, 0)|^2 (a vtkSphere of radius 0), positive on
  // [0,1]^2; a quadratic, integrated exactly by the degree-5 rule:
  // \int (x+1)^2 + y^2 = 7/3 + 1/3 = 8/3.
  vtkNew<vtkSphere> sphere;
  sphere->SetCenter(-1.0, 0.0, 0.0);
  sphere->SetRadius(0.0);
  vtkNew<vtkCVTFilter> f;
  f->SetInputData(polygons({ square(0, 0, 1) }));
  f->SetDensityFunction(sphere);
  f->SetNumberOfSites(20);
  f->SetMaximumNumberOfIterations(10);
  run(f);
  checkConsistentOutputs(f, 20, 8.0 / 3.0);

  // Moving the sphere re-executes the filter (its MTime counts).
  sphere->SetCenter(-2.0, 0.0, 0.0);
  run(f);
  // \int (x+2)^2 + y^2 = (27 - 8)/3 + 1/3 = 20/3.
  EXPECT_NEAR(sumCellArray(f, "Mass"), 20.0 / 3.0, 1e-10);
}

TEST(CVTFilter, DensityFunctionInATiltedPlaneIsEvaluatedInSpace)
{
  // rho = |p - q|^2 with q the image of (-1, 0): the same integral 8/3 as in
  // z = 0, because the embedding is rigid.
  vtkNew<vtkSphere> sphere;
  const auto q = inTiltedPlane({ -1.0, 0.0 });
  sphere->SetCenter(q[0], q[1], q[2]);
  sphere->SetRadius(0.0);
  vtkNew<vtkCVTFilter> f;
  f->SetInputData(polygons({ square(0, 0, 1) }, inTiltedPlane));
  f->SetDensityFunction(sphere);
  f->SetNumberOfSites(12);
  f->SetMaximumNumberOfIterations(5);
  run(f);
  checkConsistentOutputs(f, 12, 8.0 / 3.0, 1e-9);
}

TEST(CVTFilter, ProgressIsReportedAndAbortStopsWithConsistentOutputs)
{
  struct State
  {
    std::vector<double> Progress;
    int AbortAfter = 3;
  } state;
  vtkNew<vtkCallbackCommand> onProgress;
  onProgress->SetClientData(&state);
  onProgress->SetCallback([](vtkObject* caller, unsigned long, void* client, void* call) {
    auto* s = static_cast<State*>(client);
    s->Progress.push_back(*static_cast<double*>(call));
    if (static_cast<int>(s->Progress.size()) > s->AbortAfter)
    {
      static_cast<vtkAlgorithm*>(caller)->SetAbortExecute(1);
    }
  });

  vtkNew<vtkCVTFilter> f;
  f->SetInputData(polygons({ square(0, 0, 1) }));
  f->SetNumberOfSites(200);
  f->SetMaximumNumberOfIterations(500);
  f->SetGradientTolerance(0.0); // would run all 500 iterations
  f->AddObserver(vtkCommand::ProgressEvent, onProgress);
  run(f);
  vtkPolyData* cells = cellsOf(f);
  EXPECT_EQ(fieldString(cells, "StopReason"), "aborted");
  const int iterations = static_cast<int>(fieldNumber(cells, "Iterations"));
  EXPECT_LE(iterations, state.AbortAfter + 1);
  checkConsistentOutputs(f, 200, 1.0);
  ASSERT_FALSE(state.Progress.empty());
  for (std::size_t k = 0; k < state.Progress.size(); ++k)
  {
    EXPECT_GE(state.Progress[k], 0.0);
    EXPECT_LE(state.Progress[k], 1.0);
    if (k > 0)
    {
      EXPECT_GE(state.Progress[k], state.Progress[k - 1]);
    }
  }
  EXPECT_LT(state.Progress.front(), 0.01);

  // The next update runs again from the start (abort is not sticky).
  f->RemoveAllObservers();
  f->SetAbortExecute(0);
  f->SetMaximumNumberOfIterations(8);
  run(f);
  EXPECT_EQ(fieldNumber(cellsOf(f), "Iterations"), 8);
  EXPECT_EQ(fieldString(cellsOf(f), "StopReason"), "maximum number of iterations reached");
}

TEST(CVTFilter, SameSeedSameResultOtherSeedOtherSites)
{
  auto sitesFor = [](vtkTypeUInt64 seed) {
    vtkNew<vtkCVTFilter> f;
    f->SetInputData(polygons({ square(0, 0, 1), square(0.25, 0.25, 0.25) }));
    f->SetNumberOfSites(40);
    f->SetRandomSeed(seed);
    f->SetMaximumNumberOfIterations(10);
    f->Update();
    std::vector<double> xyz;
    vtkPolyData* sites = f->GetSitesOutput();
    for (vtkIdType i = 0; i < sites->GetNumberOfPoints(); ++i)
    {
      double p[3];
      sites->GetPoint(i, p);
      xyz.insert(xyz.end(), p, p + 3);
    }
    return xyz;
  };
  const std::vector<double> a = sitesFor(7), b = sitesFor(7), c = sitesFor(8);
  ASSERT_EQ(a.size(), 120u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(CVTFilter, LloydMethod)
{
  vtkNew<vtkCVTFilter> f;
  f->SetMethodToLloyd();
  f->SetInputData(polygons({ square(0, 0, 1) }));
  f->SetNumberOfSites(30);
  f->SetMaximumNumberOfIterations(20);
  run(f);
  checkConsistentOutputs(f, 30, 1.0);
  EXPECT_EQ(fieldString(cellsOf(f), "Optimizer"), "Lloyd");
  // Lloyd decreases F monotonically.
  vtkTable* h = f->GetHistoryOutput();
  for (vtkIdType r = 1; r < h->GetNumberOfRows(); ++r)
  {
    EXPECT_LE(h->GetValueByName(r, "Energy").ToDouble(),
      h->GetValueByName(r - 1, "Energy").ToDouble() * (1 + 1e-14));
  }
}

TEST(CVTFilter, SecondOrderMethodsConvergeAndReportStability)
{
  // The same 30 random sites in a square by P-L-BFGS(7,5), Newton and
  // Lloyd-Newton: each reaches the tolerance and reports a stable CVT.
  for (const auto& [method, optimizer] :
    { std::pair{ vtkCVTFilter::PLBFGS, "P-L-BFGS(7,5)" }, std::pair{ vtkCVTFilter::NEWTON, "Newton" },
      std::pair{ vtkCVTFilter::LLOYD_NEWTON, "Lloyd-Newton(1e-09)" } })
  {
    vtkNew<vtkCVTFilter> f;
    f->SetMethod(method);
    f->SetHessianUpdatePeriod(5);
    f->SetLloydNewtonSwitchTolerance(1e-9);
    f->SetMaximumNumberOfIterations(5000);
    f->SetInputData(polygons({ square(-1, -1, 2) }));
    f->SetNumberOfSites(30);
    f->SetRandomSeed(3);
    f->SetGradientTolerance(1e-10);
    run(f);
    vtkPolyData* cells = cellsOf(f);
    EXPECT_EQ(fieldString(cells, "Optimizer"), optimizer);
    EXPECT_EQ(fieldString(cells, "StopReason"), "gradient tolerance reached") << optimizer;
    EXPECT_LE(fieldNumber(cells, "GradientNorm"), 1e-10) << optimizer;
    EXPECT_GT(fieldNumber(cells, "SmallestHessianEigenvalue"), 0.0) << optimizer;
    EXPECT_EQ(fieldNumber(cells, "IsStable"), 1.0) << optimizer;
    checkConsistentOutputs(f, 30, 4.0);
  }
}

TEST(CVTFilter, UnstableCVTIsReportedAndStabilityCanBeTurnedOff)
{
  // Paper Fig. 2(a): two sites splitting the rectangle [0,2] x [0,1] along
  // its long axis are a CVT (the optimizer stops at once) and a saddle.
  vtkNew<vtkPoints> points;
  points->InsertNextPoint(1.0, 0.25, 0.0);
  points->InsertNextPoint(1.0, 0.75, 0.0);
  vtkNew<vtkPolyData> sites;
  sites->SetPoints(points);
  vtkNew<vtkCVTFilter> f;
  f->SetInputData(polygons({ { { 0, 0 }, { 2, 0 }, { 2, 1 }, { 0, 1 } } }));
  f->SetInitialSitesData(sites);
  run(f);
  vtkPolyData* cells = cellsOf(f);
  EXPECT_EQ(fieldNumber(cells, "Iterations"), 0.0);
  EXPECT_LT(fieldNumber(cells, "SmallestHessianEigenvalue"), 0.0);
  EXPECT_EQ(fieldNumber(cells, "IsStable"), 0.0);

  f->ComputeStabilityOff();
  run(f);
  EXPECT_EQ(cellsOf(f)->GetFieldData()->GetArray("IsStable"), nullptr);
  EXPECT_EQ(cellsOf(f)->GetFieldData()->GetArray("SmallestHessianEigenvalue"), nullptr);
}
