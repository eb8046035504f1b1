// vtkCVTFilter on volume domains: closed surfaces (convex and the bunny)
// and tetrahedral meshes (with inverted tetrahedra) give a
// vtkUnstructuredGrid of VTK_POLYHEDRON cells that vtkCellValidator accepts,
// whose volumes (divergence theorem over the face streams) add up to the
// domain's and match their Mass, with consistent sites, field data and
// history; .vtu round trips (ascii, binary, appended); exact CVT of a grid;
// densities (array on tetrahedra, implicit function); pipeline connections
// and the output type following the input; progress, abort, determinism;
// a hollow sphere surface (two nested shells) gives the shell.
#include "vtkCVTFilter.h"

#include "CVTFilterTestUtilities.h"
#include "CVTFilterVolumeUtilities.h"

#include "Domain/PolyhedronDomain.h"

#include "vtkCallbackCommand.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkPointData.h"
#include "vtkSphere.h"
#include "vtkSphereSource.h"
#include "vtkStringArray.h"
#include "vtkTable.h"
#include "vtkTrivialProducer.h"
#include "vtkXMLUnstructuredGridReader.h"
#include "vtkXMLUnstructuredGridWriter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

using namespace cvttest;

#define REQUIRE_TETGEN()                                                                          \
  if (!cvt::PolyhedronDomain::canTetrahedralize())                                               \
  GTEST_SKIP() << "built without TetGen (libtet1.5-dev): non-convex surfaces are rejected"

namespace
{

vtkUnstructuredGrid* cellsOf(vtkCVTFilter* f)
{
  return vtkUnstructuredGrid::SafeDownCast(f->GetOutputDataObject(0));
}

double fieldNumber(vtkDataObject* cells, const char* name)
{
  vtkDataArray* a = cells->GetFieldData()->GetArray(name);
  EXPECT_NE(a, nullptr) << "no field data " << name;
  return a ? a->GetTuple1(0) : NAN;
}

std::string fieldString(vtkDataObject* cells, const char* name)
{
  auto* a = vtkStringArray::SafeDownCast(cells->GetFieldData()->GetAbstractArray(name));
  EXPECT_NE(a, nullptr) << "no string field data " << name;
  return a ? a->GetValue(0) : std::string();
}

void run(vtkCVTFilter* f)
{
  vtkNew<ErrorObserver> errors;
  errors->observe(f);
  errors->observe(f->GetExecutive());
  f->Update();
  ASSERT_TRUE(errors->Errors.empty()) << errors->errorText();
}

vtkSmartPointer<vtkCVTFilter> filterFor(vtkDataObject* domain, vtkIdType sites, int iterations)
{
  auto f = vtkSmartPointer<vtkCVTFilter>::New();
  f->SetInputData(domain);
  f->SetNumberOfSites(sites);
  f->SetMaximumNumberOfIterations(iterations);
  return f;
}

enum class Validator
{
  Ignore, ///< VTK 9.1's vtkCellValidator misjudges some convex cells here
  Valid   ///< every cell must pass vtkCellValidator
};

// The checks every volume run must pass: n sites in a domain of volume
// `volume` and mass `mass` (the integral of rho); every polyhedron closed,
// outward and convex by the independent check of convexityDefect(), its
// volume its Mass when rho = 1 (to `tolerance` relative, 1e-10 for double
// input), and with `validator`, accepted by vtkCellValidator. Returns the
// number of polyhedra per site.
std::map<vtkIdType, int> checkPolyhedra(vtkCVTFilter* f, vtkIdType n, double volume, double mass,
  Validator validator = Validator::Valid, double tolerance = 1e-10)
{
  std::map<vtkIdType, int> piecesPerSite;
  vtkUnstructuredGrid* cells = cellsOf(f);
  vtkPolyData* sites = f->GetSitesOutput();
  vtkTable* history = f->GetHistoryOutput();
  EXPECT_TRUE(cells && sites && history) << "output 0 is not a vtkUnstructuredGrid";
  if (!(cells && sites && history))
  {
    return piecesPerSite;
  }
  const vtkIdType count = cells->GetNumberOfCells();
  EXPECT_GE(count, n);

  // Every cell a closed, outward, convex polyhedron; vtkCellValidator
  // agrees where it is reliable.
  if (validator == Validator::Valid)
  {
    const std::vector<int> states = validityStates(cells);
    EXPECT_EQ(static_cast<vtkIdType>(states.size()), count);
    int invalid = 0;
    for (int s : states)
    {
      invalid += s != 0;
    }
    EXPECT_EQ(invalid, 0) << "polyhedra rejected by vtkCellValidator";
  }
  const double scale = std::cbrt(volume);
  for (vtkIdType c = 0; c < count; ++c)
  {
    EXPECT_LT(convexityDefect(cells, c), 1e-9 * scale) << "cell " << c;
  }

  vtkCellData* cd = cells->GetCellData();
  auto* siteId = vtkIdTypeArray::SafeDownCast(cd->GetArray("SiteId"));
  auto* cellMass = vtkDoubleArray::SafeDownCast(cd->GetArray("Mass"));
  auto* centroid = vtkDoubleArray::SafeDownCast(cd->GetArray("Centroid"));
  auto* energy = vtkDoubleArray::SafeDownCast(cd->GetArray("Energy"));
  EXPECT_TRUE(siteId && cellMass && centroid && energy);
  if (!(siteId && cellMass && centroid && energy))
  {
    return piecesPerSite;
  }
  EXPECT_EQ(centroid->GetNumberOfComponents(), 3);
  double totalVolume = 0.0;
  std::map<vtkIdType, double> massBySite;
  for (vtkIdType c = 0; c < count; ++c)
  {
    EXPECT_EQ(cells->GetCellType(c), VTK_POLYHEDRON);
    const double v = polyhedronVolume(cells, c);
    EXPECT_GT(v, 0.0) << "cell " << c << " has inward faces or no volume";
    if (mass == volume)
    {
      EXPECT_NEAR(v, cellMass->GetValue(c), tolerance * volume / n) << "cell " << c;
    }
    totalVolume += v;
    const vtkIdType s = siteId->GetValue(c);
    EXPECT_GE(s, 0);
    EXPECT_LT(s, n);
    ++piecesPerSite[s];
    massBySite[s] += cellMass->GetValue(c);
    EXPECT_GE(energy->GetValue(c), 0.0);
    // The centroid lies in the polyhedron's bounding box.
    double bounds[6], cc[3];
    cells->GetCellBounds(c, bounds);
    centroid->GetTuple(c, cc);
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_GE(cc[k], bounds[2 * k] - 1e-9);
      EXPECT_LE(cc[k], bounds[2 * k + 1] + 1e-9);
    }
  }
  EXPECT_NEAR(totalVolume, volume, tolerance * volume);
  EXPECT_NEAR(sum(cellMass), mass, 1e-10 * mass);
  EXPECT_EQ(static_cast<vtkIdType>(piecesPerSite.size()), n) << "a site has no cell";

  // Sites: Mass summed over the pieces, Gradient with 3 components.
  EXPECT_EQ(sites->GetNumberOfPoints(), n);
  EXPECT_EQ(sites->GetNumberOfVerts(), n);
  vtkDataArray* siteMass = sites->GetPointData()->GetArray("Mass");
  vtkDataArray* gradient = sites->GetPointData()->GetArray("Gradient");
  EXPECT_TRUE(siteMass && gradient);
  if (!(siteMass && gradient))
  {
    return piecesPerSite;
  }
  EXPECT_EQ(gradient->GetNumberOfComponents(), 3);
  double gradientNorm2 = 0.0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    EXPECT_NEAR(siteMass->GetTuple1(i), massBySite[i], 1e-12 * mass);
    double g[3];
    gradient->GetTuple(i, g);
    gradientNorm2 += g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
  }

  // Field data and history: the final state, as in 2D.
  EXPECT_NEAR(fieldNumber(cells, "Energy"), sum(energy), 1e-10 * sum(energy));
  EXPECT_NEAR(fieldNumber(cells, "GradientNorm"), std::sqrt(gradientNorm2),
    1e-10 * std::sqrt(gradientNorm2) + 1e-300);
  EXPECT_FALSE(fieldString(cells, "StopReason").empty());
  EXPECT_FALSE(fieldString(cells, "Optimizer").empty());
  const int iterations = static_cast<int>(fieldNumber(cells, "Iterations"));
  EXPECT_EQ(history->GetNumberOfRows(), iterations + 1);
  EXPECT_EQ(history->GetNumberOfColumns(), 5);
  if (history->GetNumberOfRows() > 0)
  {
    EXPECT_NEAR(history->GetValueByName(iterations, "Energy").ToDouble(),
      fieldNumber(cells, "Energy"), 1e-10 * fieldNumber(cells, "Energy"));
  }
  return piecesPerSite;
}

// Writes and reads back a grid through .vtu in the given data mode.
vtkSmartPointer<vtkUnstructuredGrid> roundTrip(vtkUnstructuredGrid* grid, int mode)
{
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetInputData(grid);
  writer->SetDataMode(mode);
  writer->WriteToOutputStringOn();
  EXPECT_EQ(writer->Write(), 1);
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->ReadFromInputStringOn();
  reader->SetInputString(writer->GetOutputString());
  reader->Update();
  return reader->GetOutput();
}

} // namespace

TEST(CVTFilterVolume, CubeSurfaceGivesValidPolyhedra)
{
  // A unit cube given as 6 quads, in general position: a convex volume, so
  // one polyhedron per site, each accepted by vtkCellValidator.
  vtkSmartPointer<vtkPolyData> cube = boxSurface();
  moveToGeneralPosition(cube->GetPoints());
  vtkSmartPointer<vtkCVTFilter> g = filterFor(cube, 60, 40);
  run(g);
  for (const auto& p : checkPolyhedra(g, 60, 1.0, 1.0))
  {
    EXPECT_EQ(p.second, 1) << "site " << p.first;
  }

  // The axis-aligned cube: the same by the independent checks.
  vtkSmartPointer<vtkCVTFilter> f = filterFor(boxSurface(), 60, 40);
  run(f);
  const auto pieces = checkPolyhedra(f, 60, 1.0, 1.0, Validator::Ignore);
  for (const auto& p : pieces)
  {
    EXPECT_EQ(p.second, 1) << "site " << p.first;
  }
  // L-BFGS lowered F, and the gradient is 2 m (x - c) per site.
  vtkTable* h = f->GetHistoryOutput();
  EXPECT_LT(h->GetValueByName(h->GetNumberOfRows() - 1, "Energy").ToDouble(),
    h->GetValueByName(0, "Energy").ToDouble());
  vtkUnstructuredGrid* cells = cellsOf(f);
  vtkPolyData* sites = f->GetSitesOutput();
  auto* siteId = vtkIdTypeArray::SafeDownCast(cells->GetCellData()->GetArray("SiteId"));
  for (vtkIdType c = 0; c < cells->GetNumberOfCells(); ++c)
  {
    const vtkIdType s = siteId->GetValue(c);
    double x[3], cc[3], g[3];
    sites->GetPoint(s, x);
    cells->GetCellData()->GetArray("Centroid")->GetTuple(c, cc);
    sites->GetPointData()->GetArray("Gradient")->GetTuple(s, g);
    const double m = cells->GetCellData()->GetArray("Mass")->GetTuple1(c);
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_NEAR(g[k], 2.0 * m * (x[k] - cc[k]), 1e-12);
      EXPECT_GE(x[k], 0.0);
      EXPECT_LE(x[k], 1.0);
    }
  }
}

TEST(CVTFilterVolume, VtuRoundTripKeepsFaceStreamsAndArrays)
{
  vtkSmartPointer<vtkCVTFilter> f = filterFor(boxSurface(-1.0, 2.0), 25, 10);
  run(f);
  vtkUnstructuredGrid* cells = cellsOf(f);
  ASSERT_NE(cells, nullptr);
  for (int mode : { vtkXMLWriter::Ascii, vtkXMLWriter::Binary, vtkXMLWriter::Appended })
  {
    SCOPED_TRACE("data mode " + std::to_string(mode));
    vtkSmartPointer<vtkUnstructuredGrid> back = roundTrip(cells, mode);
    ASSERT_EQ(back->GetNumberOfCells(), cells->GetNumberOfCells());
    ASSERT_EQ(back->GetNumberOfPoints(), cells->GetNumberOfPoints());
    for (vtkIdType p = 0; p < cells->GetNumberOfPoints(); ++p)
    {
      double a[3], b[3];
      cells->GetPoint(p, a);
      back->GetPoint(p, b);
      for (int k = 0; k < 3; ++k)
      {
        EXPECT_EQ(a[k], b[k]);
      }
    }
    for (vtkIdType c = 0; c < cells->GetNumberOfCells(); ++c)
    {
      ASSERT_EQ(back->GetCellType(c), VTK_POLYHEDRON);
      vtkNew<vtkIdList> a, b;
      cells->GetFaceStream(c, a);
      back->GetFaceStream(c, b);
      ASSERT_EQ(a->GetNumberOfIds(), b->GetNumberOfIds()) << "cell " << c;
      for (vtkIdType k = 0; k < a->GetNumberOfIds(); ++k)
      {
        EXPECT_EQ(a->GetId(k), b->GetId(k));
      }
    }
    for (const char* name : { "SiteId", "Mass", "Centroid", "Energy" })
    {
      vtkDataArray* a = cells->GetCellData()->GetArray(name);
      vtkDataArray* b = back->GetCellData()->GetArray(name);
      ASSERT_NE(b, nullptr) << name;
      ASSERT_EQ(a->GetNumberOfComponents(), b->GetNumberOfComponents());
      for (vtkIdType t = 0; t < a->GetNumberOfTuples(); ++t)
      {
        for (int k = 0; k < a->GetNumberOfComponents(); ++k)
        {
          EXPECT_EQ(a->GetComponent(t, k), b->GetComponent(t, k)) << name;
        }
      }
    }
    for (const char* name : { "Energy", "GradientNorm", "Iterations" })
    {
      ASSERT_NE(back->GetFieldData()->GetArray(name), nullptr) << name;
      EXPECT_EQ(back->GetFieldData()->GetArray(name)->GetTuple1(0), fieldNumber(cells, name));
    }
    EXPECT_EQ(validityStates(back), validityStates(cells));
  }
}

TEST(CVTFilterVolume, BunnyMassesAddUpToItsVolume)
{
  REQUIRE_TETGEN();
  vtkSmartPointer<vtkPolyData> bunny = readOff(VTKCVT_TEST_DATA_DIR "/bunny.off");
  ASSERT_EQ(bunny->GetNumberOfPolys(), 3674);
  const double volume = enclosedVolume(bunny);
  EXPECT_NEAR(volume, 194.288, 1e-3); // Testing/Data/README.md
  vtkSmartPointer<vtkCVTFilter> f = filterFor(bunny, 150, 3);
  run(f);
  // The bunny is not convex: cells that meet its reflex edges come as
  // several convex polyhedra (vtkCellValidator's orientation test, which
  // measures faces against the bounding-box centre, misjudges many of the
  // thin ones, so only the independent checks apply).
  const auto pieces = checkPolyhedra(f, 150, volume, volume, Validator::Ignore);
  int single = 0;
  for (const auto& p : pieces)
  {
    single += p.second == 1;
  }
  EXPECT_GT(single, 0);
  EXPECT_LT(single, 150);
}

TEST(CVTFilterVolume, SliverPolygonsAreTriangulated)
{
  // A non-convex prism whose caps VTK's ear cutting rejects.
  double area = 0.0, volume = 0.0;
  vtkSmartPointer<vtkPolyData> input = sliverPrism(area, volume);
  vtkNew<vtkCVTFilter> f;
  f->SetInputData(input);
  f->SetNumberOfSites(100);
  f->SetMaximumNumberOfIterations(20);
  f->Update();
  vtkUnstructuredGrid* cells = vtkUnstructuredGrid::SafeDownCast(f->GetOutput());
  ASSERT_NE(cells, nullptr);
  ASSERT_GT(cells->GetNumberOfCells(), 0);
  EXPECT_NEAR(sum(cells->GetCellData()->GetArray("Mass")), volume, 1e-9 * volume);
}

TEST(CVTFilterVolume, TetrahedralMeshWithInvertedTetrahedra)
{
  // 48 Kuhn tetrahedra of the unit cube, every other one listed inverted,
  // in general position (for vtkCellValidator).
  vtkSmartPointer<vtkUnstructuredGrid> mesh = boxTetrahedra(2, true);
  moveToGeneralPosition(mesh->GetPoints());
  vtkSmartPointer<vtkCVTFilter> f = filterFor(mesh, 30, 20);
  run(f);
  const auto pieces = checkPolyhedra(f, 30, 1.0, 1.0);
  for (const auto& p : pieces)
  {
    EXPECT_EQ(p.second, 1) << "the cube is convex, site " << p.first;
  }
}

// A mesh generator's grid (Gmsh's VTK export, Netgen, ...) lists points,
// edges and boundary triangles before the tetrahedra: the domain is the
// tetrahedra, the same CVT as from the tetrahedra alone.
TEST(CVTFilterVolume, LowerDimensionalCellsBesideTetrahedraAreLeftOut)
{
  vtkSmartPointer<vtkUnstructuredGrid> tetrahedra = boxTetrahedra(2);
  auto annotated = vtkSmartPointer<vtkUnstructuredGrid>::New();
  annotated->SetPoints(tetrahedra->GetPoints());
  const vtkIdType corner[1] = { 0 }, edge[2] = { 0, 1 }, face[3] = { 0, 1, 3 };
  annotated->InsertNextCell(VTK_VERTEX, 1, corner);
  annotated->InsertNextCell(VTK_LINE, 2, edge);
  annotated->InsertNextCell(VTK_TRIANGLE, 3, face);
  for (vtkIdType c = 0; c < tetrahedra->GetNumberOfCells(); ++c)
  {
    vtkNew<vtkIdList> ids;
    tetrahedra->GetCellPoints(c, ids);
    annotated->InsertNextCell(VTK_TETRA, ids);
  }
  vtkSmartPointer<vtkCVTFilter> plain = filterFor(tetrahedra, 30, 20);
  vtkSmartPointer<vtkCVTFilter> mixed = filterFor(annotated, 30, 20);
  run(plain);
  run(mixed);
  checkPolyhedra(mixed, 30, 1.0, 1.0, Validator::Ignore); // axis-aligned
  vtkDataObject* a = plain->GetOutputDataObject(0);
  vtkDataObject* b = mixed->GetOutputDataObject(0);
  EXPECT_NEAR(sum(vtkDataSet::SafeDownCast(b)->GetCellData()->GetArray("Mass")), 1.0, 1e-12);
  EXPECT_EQ(a->GetFieldData()->GetArray("Energy")->GetTuple1(0),
    b->GetFieldData()->GetArray("Energy")->GetTuple1(0));
}

// Hexahedra and wedges (extruded and structured meshes) are cut into
// tetrahedra that conform across their shared faces: the box [0,2]x[0,1]^2
// as a hexahedron beside two wedges, a quadrilateral face shared by the
// hexahedron and a wedge; every polyhedron is checked, and the masses add
// up to the box's volume 2.
TEST(CVTFilterVolume, HexahedraAndWedgesAreCutIntoTetrahedra)
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (int z = 0; z <= 1; ++z) // id = 6 z + 3 y + x
  {
    for (int y = 0; y <= 1; ++y)
    {
      for (int x = 0; x <= 2; ++x)
      {
        points->InsertNextPoint(x, y, z);
      }
    }
  }
  grid->SetPoints(points);
  const vtkIdType hexahedron[8] = { 0, 1, 4, 3, 6, 7, 10, 9 };
  const vtkIdType wedge1[6] = { 1, 5, 2, 7, 11, 8 }, wedge2[6] = { 1, 4, 5, 7, 10, 11 };
  const vtkIdType face[4] = { 0, 1, 4, 3 };
  grid->InsertNextCell(VTK_QUAD, 4, face); // a boundary face, left out
  grid->InsertNextCell(VTK_HEXAHEDRON, 8, hexahedron);
  grid->InsertNextCell(VTK_WEDGE, 6, wedge1);
  grid->InsertNextCell(VTK_WEDGE, 6, wedge2);
  vtkSmartPointer<vtkCVTFilter> f = filterFor(grid, 30, 20);
  run(f);
  checkPolyhedra(f, 30, 2.0, 2.0, Validator::Ignore); // axis-aligned
}

// A grid of only faces and lines (a mesher's surface mesh) is the closed
// surface of its faces.
TEST(CVTFilterVolume, GridOfBoundaryFacesIsAClosedSurface)
{
  vtkSmartPointer<vtkPolyData> box = boxSurface();
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(box->GetPoints());
  const vtkIdType edge[2] = { 0, 1 };
  grid->InsertNextCell(VTK_LINE, 2, edge);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < box->GetNumberOfCells(); ++c)
  {
    box->GetCellPoints(c, ids);
    grid->InsertNextCell(ids->GetNumberOfIds() == 4 ? VTK_QUAD : VTK_POLYGON, ids);
  }
  vtkSmartPointer<vtkCVTFilter> f = filterFor(grid, 30, 20);
  run(f);
  checkPolyhedra(f, 30, 1.0, 1.0, Validator::Ignore); // axis-aligned
}

TEST(CVTFilterVolume, DensityArrayOnTetrahedra)
{
  // rho = 1 + x + 2y + 3z at the vertices: \int rho over the cube = 4. The
  // cells are clipped tetrahedron by tetrahedron and merged back: the cube
  // is convex, so still one polyhedron per site.
  vtkSmartPointer<vtkUnstructuredGrid> mesh = boxTetrahedra(3, true);
  vtkNew<vtkDoubleArray> rho;
  rho->SetName("rho");
  for (vtkIdType p = 0; p < mesh->GetNumberOfPoints(); ++p)
  {
    double x[3];
    mesh->GetPoint(p, x);
    rho->InsertNextValue(1.0 + x[0] + 2.0 * x[1] + 3.0 * x[2]);
  }
  mesh->GetPointData()->AddArray(rho);
  vtkSmartPointer<vtkCVTFilter> f = filterFor(mesh, 40, 15);
  f->SetDensityArrayName("rho");
  run(f);
  const auto pieces = checkPolyhedra(f, 40, 1.0, 4.0, Validator::Ignore);
  for (const auto& p : pieces)
  {
    EXPECT_EQ(p.second, 1) << "site " << p.first;
  }
  // Denser where rho is larger: more sites in the upper half (z > 1/2).
  int upper = 0;
  for (vtkIdType i = 0; i < 40; ++i)
  {
    upper += f->GetSitesOutput()->GetPoint(i)[2] > 0.5;
  }
  EXPECT_GT(upper, 20);
}

TEST(CVTFilterVolume, DensityFunctionInSpace)
{
  // rho = |x - (2, 0, 0)|^2 (vtkSphere of radius 0): \int over the unit
  // cube = 7/3 + 1/3 + 1/3 = 3, a quadratic the degree-5 rule integrates
  // exactly.
  vtkNew<vtkSphere> sphere;
  sphere->SetCenter(2.0, 0.0, 0.0);
  sphere->SetRadius(0.0);
  vtkSmartPointer<vtkCVTFilter> f = filterFor(boxSurface(), 30, 10);
  f->SetDensityFunction(sphere);
  run(f);
  checkPolyhedra(f, 30, 1.0, 3.0, Validator::Ignore);
}

TEST(CVTFilterVolume, GridOfSitesIsAnExactCVT)
{
  // 3^3 sites at the centres of the sub-cubes of [0, 3]^3: a CVT (the
  // co-spherical case: 8 sites on a sphere around every inner grid
  // vertex) with F = A^{5/3} / (4 n^{2/3}) = 27^{5/3} / 36 and grad F = 0;
  // each cell is a unit cube.
  vtkNew<vtkPolyData> grid;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (int k = 0; k < 3; ++k)
  {
    for (int j = 0; j < 3; ++j)
    {
      for (int i = 0; i < 3; ++i)
      {
        points->InsertNextPoint(i + 0.5, j + 0.5, k + 0.5);
      }
    }
  }
  grid->SetPoints(points);
  vtkSmartPointer<vtkCVTFilter> f = filterFor(boxSurface(0.0, 3.0), 0, 0);
  f->SetInitialSitesData(grid);
  run(f);
  checkPolyhedra(f, 27, 27.0, 27.0);
  vtkUnstructuredGrid* cells = cellsOf(f);
  EXPECT_NEAR(fieldNumber(cells, "Energy"), std::pow(27.0, 5.0 / 3.0) / 36.0, 1e-12);
  EXPECT_LT(fieldNumber(cells, "GradientNorm"), 1e-12);
  // A CVT, yet not a local minimum of F: the Hessian has a negative
  // eigenvalue (EveryMethodReachesTheSameStableCVT descends from near it to lower F).
  EXPECT_EQ(fieldNumber(cells, "IsStable"), 0.0);
  EXPECT_LT(fieldNumber(cells, "SmallestHessianEigenvalue"), 0.0);
  ASSERT_EQ(cells->GetNumberOfCells(), 27);
  for (vtkIdType c = 0; c < 27; ++c)
  {
    EXPECT_NEAR(polyhedronVolume(cells, c), 1.0, 1e-12);
    vtkIdType nfaces;
    const vtkIdType* stream;
    cells->GetFaceStream(c, nfaces, stream);
    EXPECT_EQ(nfaces, 6) << "cell " << c << " is not a clean cube";
    EXPECT_EQ(cells->GetCell(c)->GetNumberOfPoints(), 8) << "cell " << c;
  }
}

TEST(CVTFilterVolume, PipelineConnectionAndOutputTypeFollowTheInput)
{
  // A closed sphere surface from a source: known only once the source has
  // run, so the first update replaces the placeholder output.
  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(16);
  sphere->SetPhiResolution(12);
  vtkNew<vtkCVTFilter> f;
  f->SetInputConnection(sphere->GetOutputPort());
  f->SetNumberOfSites(20);
  f->SetMaximumNumberOfIterations(5);
  run(f);
  sphere->Update();
  // The sphere's float coordinates make it convex only up to rounding: its
  // cells are convex parts that miss dents of that depth (1e-7 of the
  // diameter), so volumes agree to 1e-7.
  const double volume = enclosedVolume(sphere->GetOutput());
  checkPolyhedra(f, 20, volume, volume, Validator::Ignore, 1e-7);

  // A planar input gives polygons again, a tetrahedral mesh polyhedra.
  f->SetInputData(polygons({ square(0, 0, 1) }));
  run(f);
  ASSERT_NE(vtkPolyData::SafeDownCast(f->GetOutputDataObject(0)), nullptr);
  EXPECT_EQ(vtkPolyData::SafeDownCast(f->GetOutputDataObject(0))->GetNumberOfPolys(), 20);
  f->SetInputData(boxTetrahedra(1));
  run(f);
  checkPolyhedra(f, 20, 1.0, 1.0, Validator::Ignore);
}

TEST(CVTFilterVolume, ProgressAbortAndDeterminism)
{
  struct State
  {
    std::vector<double> Progress;
  } state;
  vtkNew<vtkCallbackCommand> onProgress;
  onProgress->SetClientData(&state);
  onProgress->SetCallback([](vtkObject* caller, unsigned long, void* client, void* call) {
    auto* s = static_cast<State*>(client);
    s->Progress.push_back(*static_cast<double*>(call));
    if (s->Progress.size() > 3)
    {
      static_cast<vtkAlgorithm*>(caller)->SetAbortExecute(1);
    }
  });
  vtkSmartPointer<vtkCVTFilter> f = filterFor(boxSurface(), 100, 300);
  f->SetGradientTolerance(0.0);
  f->AddObserver(vtkCommand::ProgressEvent, onProgress);
  run(f);
  EXPECT_EQ(fieldString(cellsOf(f), "StopReason"), "aborted");
  EXPECT_LE(fieldNumber(cellsOf(f), "Iterations"), 4);
  checkPolyhedra(f, 100, 1.0, 1.0, Validator::Ignore);
  for (std::size_t k = 1; k < state.Progress.size(); ++k)
  {
    EXPECT_GE(state.Progress[k], state.Progress[k - 1]);
  }

  auto sitesFor = [](vtkTypeUInt64 seed) {
    vtkSmartPointer<vtkCVTFilter> g = filterFor(boxTetrahedra(2), 30, 8);
    g->SetRandomSeed(seed);
    g->Update();
    std::vector<double> xyz;
    for (vtkIdType i = 0; i < g->GetSitesOutput()->GetNumberOfPoints(); ++i)
    {
      const double* p = g->GetSitesOutput()->GetPoint(i);
      xyz.insert(xyz.end(), p, p + 3);
    }
    return xyz;
  };
  const std::vector<double> a = sitesFor(3), b = sitesFor(3), c = sitesFor(4);
  ASSERT_EQ(a.size(), 90u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(CVTFilterVolume, EveryMethodReachesTheSameStableCVT)
{
  // 3^3 sites near the centres of the sub-cubes of [0, 3]^3, each moved by
  // up to 0.08 (a deterministic pattern). The grid itself is a CVT with
  // F = 27^{5/3} / 36 but a saddle of F (checked below): descent from near
  // it reaches a lower CVT. Every method, through the same objective
  // interface, must reach one and the same stable CVT (Lloyd only
  // linearly, so its checks are looser), below the grid's energy. The
  // domain once as a surface, once as tetrahedra (cells then clipped by
  // tetrahedra and merged).
  vtkNew<vtkPolyData> start;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  int m = 0;
  for (int k = 0; k < 3; ++k)
  {
    for (int j = 0; j < 3; ++j)
    {
      for (int i = 0; i < 3; ++i, ++m)
      {
        const double d[3] = { 0.08 * std::sin(1.0 + 3.1 * m), 0.08 * std::sin(2.0 + 1.7 * m),
          0.08 * std::cos(0.5 + 2.3 * m) };
        points->InsertNextPoint(i + 0.5 + d[0], j + 0.5 + d[1], k + 0.5 + d[2]);
      }
    }
  }
  start->SetPoints(points);
  const double exact = std::pow(27.0, 5.0 / 3.0) / 36.0;
  double reference = -1.0;

  vtkSmartPointer<vtkUnstructuredGrid> tetrahedra = boxTetrahedra(2);
  vtkPoints* meshPoints = tetrahedra->GetPoints();
  for (vtkIdType p = 0; p < meshPoints->GetNumberOfPoints(); ++p)
  {
    double x[3];
    meshPoints->GetPoint(p, x);
    meshPoints->SetPoint(p, 3.0 * x[0], 3.0 * x[1], 3.0 * x[2]);
  }
  const std::pair<const char*, vtkSmartPointer<vtkDataObject>> domains[] = {
    { "surface", boxSurface(0.0, 3.0) }, { "tetrahedra", tetrahedra }
  };
  const std::pair<int, const char*> methods[] = { { vtkCVTFilter::LLOYD, "Lloyd" },
    { vtkCVTFilter::LBFGS, "L-BFGS" }, { vtkCVTFilter::PLBFGS, "P-L-BFGS" },
    { vtkCVTFilter::NEWTON, "Newton" }, { vtkCVTFilter::LLOYD_NEWTON, "Lloyd-Newton" } };
  for (const auto& domain : domains)
  {
    for (const auto& method : methods)
    {
      SCOPED_TRACE(std::string(domain.first) + ", " + method.second);
      vtkSmartPointer<vtkCVTFilter> f = filterFor(domain.second, 0, 400);
      f->SetInitialSitesData(start);
      f->SetMethod(method.first);
      f->SetGradientTolerance(1e-10);
      f->SetLloydNewtonSwitchTolerance(1e-4);
      f->SetToleranceModeToAbsolute(); // both as stated, in [0,3]^3's units
      run(f);
      checkPolyhedra(f, 27, 27.0, 27.0, Validator::Ignore);
      vtkUnstructuredGrid* cells = cellsOf(f);
      const double energy = fieldNumber(cells, "Energy");
      EXPECT_LT(energy, exact - 1e-3);
      if (reference < 0.0)
      {
        reference = energy; // the first run, Lloyd on the surface
      }
      EXPECT_NEAR(energy, reference, 1e-9 * reference);
      if (method.first != vtkCVTFilter::LLOYD)
      {
        EXPECT_LT(fieldNumber(cells, "GradientNorm"), 1e-10);
      }
      EXPECT_EQ(fieldNumber(cells, "IsStable"), 1.0);
      EXPECT_GT(fieldNumber(cells, "SmallestHessianEigenvalue"), 0.0);
    }
  }
}

TEST(CVTFilterVolume, HollowSphereSurfaceGivesTheShell)
{
  REQUIRE_TETGEN();
  // Two closed sphere surfaces, the inner one (radius 0.5) a cavity: both
  // come outward from the source, the filter turns the inner one inward.
  vtkNew<vtkSphereSource> outer, inner;
  outer->SetThetaResolution(16);
  outer->SetPhiResolution(12);
  inner->SetRadius(0.25); // the source's radius is 0.5 by default
  inner->SetThetaResolution(12);
  inner->SetPhiResolution(8);
  for (vtkSphereSource* s : { outer.Get(), inner.Get() })
  {
    s->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
    s->Update();
  }
  vtkPolyData* a = outer->GetOutput();
  vtkPolyData* b = inner->GetOutput();
  auto shell = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkIdList> ids;
  for (vtkPolyData* part : { a, b })
  {
    const vtkIdType offset = points->GetNumberOfPoints();
    for (vtkIdType i = 0; i < part->GetNumberOfPoints(); ++i)
    {
      points->InsertNextPoint(part->GetPoint(i));
    }
    for (vtkIdType c = 0; c < part->GetNumberOfCells(); ++c)
    {
      part->GetCellPoints(c, ids);
      polys->InsertNextCell(ids->GetNumberOfIds());
      for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
      {
        polys->InsertCellPoint(ids->GetId(k) + offset);
      }
    }
  }
  shell->SetPoints(points);
  shell->SetPolys(polys);
  const double volume = enclosedVolume(a) - enclosedVolume(b);
  ASSERT_GT(enclosedVolume(b), 0.0);
  vtkSmartPointer<vtkCVTFilter> f = filterFor(shell, 80, 5);
  run(f);
  // Not convex: as for the bunny, the independent checks (closed, outward,
  // convex pieces, volumes = Mass, total = the shell's volume).
  checkPolyhedra(f, 80, volume, volume, Validator::Ignore);
  // No piece reaches into the cavity: every piece's centroid (inside the
  // convex piece) is outside the inner (convex) polyhedron.
  vtkUnstructuredGrid* cells = cellsOf(f);
  auto* centroid = vtkDoubleArray::SafeDownCast(cells->GetCellData()->GetArray("Centroid"));
  ASSERT_NE(centroid, nullptr);
  for (vtkIdType c = 0; c < cells->GetNumberOfCells(); ++c)
  {
    double p[3];
    centroid->GetTuple(c, p);
    bool inCavity = true;
    for (vtkIdType t = 0; t < b->GetNumberOfCells() && inCavity; ++t)
    {
      b->GetCellPoints(t, ids);
      double u[3], v[3], w[3];
      b->GetPoint(ids->GetId(0), u);
      b->GetPoint(ids->GetId(1), v);
      b->GetPoint(ids->GetId(2), w);
      const double e1[3] = { v[0] - u[0], v[1] - u[1], v[2] - u[2] };
      const double e2[3] = { w[0] - u[0], w[1] - u[1], w[2] - u[2] };
      const double n[3] = { e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
        e1[0] * e2[1] - e1[1] * e2[0] };
      inCavity = n[0] * (p[0] - u[0]) + n[1] * (p[1] - u[1]) + n[2] * (p[2] - u[2]) < 0.0;
    }
    EXPECT_FALSE(inCavity) << "cell " << c;
  }
}
