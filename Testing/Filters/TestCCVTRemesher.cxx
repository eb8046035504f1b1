// vtkCCVTRemesher end to end: outputs and their arrays on the bunny,
// polygon and strip input, open surfaces, a cube's edges kept as feature
// lines, initial sites, density, progress
// and abort, determinism, properties; bad input gives errors and empty
// outputs, never a crash.
#include "vtkCCVTRemesher.h"

#include "CVTFilterTestUtilities.h"
#include "CVTFilterVolumeUtilities.h"

#include "vtkCallbackCommand.h"
#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkStringArray.h"
#include "vtkTable.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

using namespace cvttest;

namespace
{
vtkSmartPointer<vtkPolyData> bunny()
{
  return readOff(std::string(VTKCVT_TEST_DATA_DIR) + "/bunny.off");
}

// The surface of the cube [0,1]^3 as k x k quads per face (outward), or as
// triangle strips (one strip per row of quads).
vtkSmartPointer<vtkPolyData> cube(int k, bool strips)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> cells;
  std::map<std::array<int, 3>, vtkIdType> index;
  const auto point = [&](std::array<int, 3> g) {
    auto found = index.find(g);
    if (found != index.end())
    {
      return found->second;
    }
    const vtkIdType id = points->InsertNextPoint(
      static_cast<double>(g[0]) / k, static_cast<double>(g[1]) / k, static_cast<double>(g[2]) / k);
    return index[g] = id;
  };
  for (int axis = 0; axis < 3; ++axis)
  {
    for (int side = 0; side < 2; ++side)
    {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int j = 0; j < k; ++j)
      {
        std::vector<vtkIdType> strip;
        for (int i = 0; i < k; ++i)
        {
          std::array<std::array<int, 3>, 4> corners;
          for (int c = 0; c < 4; ++c)
          {
            std::array<int, 3> g{};
            g[axis] = side * k;
            g[u] = i + ((c == 1 || c == 2) ? 1 : 0);
            g[v] = j + (c >= 2 ? 1 : 0);
            corners[c] = g;
          }
          // (u, v) is right-handed with the axis: counter-clockwise seen from
          // +axis; flip on the low side to face outward.
          std::array<vtkIdType, 4> q = { point(corners[0]), point(corners[1]), point(corners[2]), point(corners[3]) };
          if (side == 0)
          {
            std::swap(q[1], q[3]);
          }
          if (!strips)
          {
            cells->InsertNextCell(4, q.data());
          }
          else
          {
            // Quad (q0, q1, q2, q3) as triangles (q0, q1, q3), (q1, q2, q3).
            const vtkIdType t1[3] = { q[0], q[1], q[3] }, t2[3] = { q[1], q[2], q[3] };
            cells->InsertNextCell(3, t1);
            cells->InsertNextCell(3, t2);
          }
        }
      }
    }
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(points);
  if (strips)
  {
    // One strip per triangle pair is still a strip: (q0, q1, q3, q2).
    vtkNew<vtkCellArray> s;
    auto it = vtk::TakeSmartPointer(cells->NewIterator());
    std::vector<vtkIdType> first;
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
    {
      vtkIdType n;
      const vtkIdType* ids;
      it->GetCurrentCell(n, ids);
      if (first.empty())
      {
        first.assign(ids, ids + 3);
      }
      else
      {
        const vtkIdType strip[4] = { first[0], first[1], first[2], ids[1] };
        s->InsertNextCell(4, strip);
        first.clear();
      }
    }
    pd->SetStrips(s);
  }
  else
  {
    pd->SetPolys(cells);
  }
  return pd;
}

double surfaceArea(vtkPolyData* pd)
{
  double area = 0.0;
  auto it = vtk::TakeSmartPointer(pd->GetPolys()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    vtkIdType n;
    const vtkIdType* ids;
    it->GetCurrentCell(n, ids);
    double a[3], b[3], c[3];
    pd->GetPoint(ids[0], a);
    for (vtkIdType k = 1; k + 1 < n; ++k)
    {
      pd->GetPoint(ids[k], b);
      pd->GetPoint(ids[k + 1], c);
      const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
      const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
      const double w[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0] };
      area += 0.5 * std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    }
  }
  return area;
}

// Edges used once (boundary) and more than twice (non-manifold).
void edgeCounts(vtkPolyData* pd, long long& boundary, long long& nonManifold)
{
  std::map<std::pair<vtkIdType, vtkIdType>, int> count;
  auto it = vtk::TakeSmartPointer(pd->GetPolys()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    vtkIdType n;
    const vtkIdType* ids;
    it->GetCurrentCell(n, ids);
    for (vtkIdType k = 0; k < n; ++k)
    {
      const vtkIdType a = ids[k], b = ids[(k + 1) % n];
      ++count[{ std::min(a, b), std::max(a, b) }];
    }
  }
  boundary = nonManifold = 0;
  for (const auto& e : count)
  {
    boundary += e.second == 1;
    nonManifold += e.second > 2;
  }
}

double arraySum(vtkDataArray* a)
{
  double s = 0.0;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    s += a->GetTuple1(i);
  }
  return s;
}

std::string lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

void expectFailure(vtkCCVTRemesher* f, std::initializer_list<const char*> keywords)
{
  vtkNew<ErrorObserver> errors;
  errors->observe(f);
  errors->observe(f->GetExecutive());
  EXPECT_EQ(f->GetExecutive()->Update(), 0) << "the update should fail";
  ASSERT_FALSE(errors->Errors.empty()) << "no error was reported";
  const std::string text = lower(errors->errorText());
  bool named = false;
  for (const char* k : keywords)
  {
    named = named || text.find(lower(k)) != std::string::npos;
  }
  EXPECT_TRUE(named) << "the error does not name the problem:\n" << errors->errorText();
  EXPECT_EQ(f->GetOutput()->GetNumberOfPoints(), 0);
  EXPECT_EQ(f->GetOutput()->GetNumberOfCells(), 0);
  EXPECT_EQ(f->GetCellsOutput()->GetNumberOfCells(), 0);
  EXPECT_EQ(f->GetHistoryOutput()->GetNumberOfRows(), 0);
}
} // namespace

TEST(CCVTRemesher, BunnyOutputs)
{
  vtkSmartPointer<vtkPolyData> input = bunny();
  const double area = surfaceArea(input);
  vtkNew<vtkCCVTRemesher> f;
  f->SetInputData(input);
  f->SetNumberOfSites(1500);
  f->SetMaximumNumberOfIterations(60);
  f->Update();

  vtkPolyData* remesh = f->GetOutput();
  ASSERT_EQ(remesh->GetNumberOfPoints(), 1500);
  EXPECT_EQ(remesh->GetNumberOfPolys(), 2 * 1500 - 4); // closed, genus 0
  long long boundary, nonManifold;
  edgeCounts(remesh, boundary, nonManifold);
  EXPECT_EQ(boundary, 0);
  EXPECT_EQ(nonManifold, 0);
  vtkDataArray* mass = remesh->GetPointData()->GetArray("Mass");
  ASSERT_NE(mass, nullptr);
  EXPECT_EQ(mass->GetNumberOfTuples(), 1500);
  EXPECT_NEAR(arraySum(mass), area, 1e-9 * area);
  for (const char* name : { "Energy", "GradientNorm", "Iterations", "Evaluations", "StopReason",
         "StopMessage", "Optimizer", "MeshReport" })
  {
    EXPECT_NE(remesh->GetFieldData()->GetAbstractArray(name), nullptr) << name;
  }

  vtkPolyData* cells = f->GetCellsOutput();
  ASSERT_GT(cells->GetNumberOfCells(), 1500);
  for (const char* name : { "SiteId", "Mass", "Centroid", "Energy" })
  {
    ASSERT_NE(cells->GetCellData()->GetArray(name), nullptr) << name;
    EXPECT_EQ(cells->GetCellData()->GetArray(name)->GetNumberOfTuples(), cells->GetNumberOfCells());
  }
  EXPECT_EQ(cells->GetCellData()->GetArray("Centroid")->GetNumberOfComponents(), 3);
  EXPECT_NEAR(arraySum(cells->GetCellData()->GetArray("Mass")), area, 1e-9 * area);
  EXPECT_NEAR(surfaceArea(cells), area, 1e-9 * area);
  double range[2];
  cells->GetCellData()->GetArray("SiteId")->GetRange(range);
  EXPECT_EQ(range[0], 0);
  EXPECT_EQ(range[1], 1499);
  // The energy in the field data is the sum of the cells' energies.
  EXPECT_NEAR(arraySum(cells->GetCellData()->GetArray("Energy")),
    remesh->GetFieldData()->GetArray("Energy")->GetTuple1(0), 1e-12);

  vtkTable* history = f->GetHistoryOutput();
  ASSERT_GE(history->GetNumberOfRows(), 2);
  for (const char* name : { "Iteration", "Energy", "GradientNorm", "Evaluations", "Seconds" })
  {
    EXPECT_NE(history->GetColumnByName(name), nullptr) << name;
  }
  EXPECT_LT(history->GetValueByName(history->GetNumberOfRows() - 1, "Energy").ToDouble(),
    history->GetValueByName(0, "Energy").ToDouble());
}

TEST(CCVTRemesher, PolygonsAndStripsAreTriangulated)
{
  for (bool strips : { false, true })
  {
    vtkSmartPointer<vtkPolyData> input = cube(6, strips);
    vtkNew<vtkCCVTRemesher> f;
    f->SetInputData(input);
    f->SetNumberOfSites(400);
    f->SetMaximumNumberOfIterations(40);
    f->Update();
    ASSERT_EQ(f->GetOutput()->GetNumberOfPoints(), 400) << "strips " << strips;
    long long boundary, nonManifold;
    edgeCounts(f->GetOutput(), boundary, nonManifold);
    EXPECT_EQ(boundary, 0);
    EXPECT_EQ(nonManifold, 0);
    EXPECT_NEAR(arraySum(f->GetOutput()->GetPointData()->GetArray("Mass")), 6.0, 1e-9);
  }
}

TEST(CCVTRemesher, CubeEdgesAreKeptAsFeatureLines)
{
  // Every triangle of the remesh lies in a face of the cube [0,1]^3 when
  // the edges are feature lines; without them some cut across an edge.
  const auto trianglesInAFace = [](vtkPolyData* mesh, long long& outside) {
    outside = 0;
    auto it = vtk::TakeSmartPointer(mesh->GetPolys()->NewIterator());
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
    {
      const vtkIdList* ids = it->GetCurrentCell();
      bool inAFace = false;
      for (int axis = 0; axis < 3; ++axis)
      {
        for (double side : { 0.0, 1.0 })
        {
          bool all = true;
          for (vtkIdType k = 0; k < 3; ++k)
          {
            double p[3];
            mesh->GetPoint(const_cast<vtkIdList*>(ids)->GetId(k), p);
            all = all && std::abs(p[axis] - side) < 1e-14;
          }
          inAFace = inAFace || all;
        }
      }
      outside += !inAFace;
    }
  };
  vtkNew<vtkCCVTRemesher> f;
  f->SetInputData(cube(4, false));
  f->SetNumberOfSites(400);
  f->SetMaximumNumberOfIterations(40);
  EXPECT_EQ(f->GetFeatureAngle(), 45.0);
  f->Update();
  vtkPolyData* kept = f->GetOutput();
  ASSERT_EQ(kept->GetNumberOfPoints(), 400);
  EXPECT_EQ(kept->GetFieldData()->GetArray("FeatureLines")->GetTuple1(0), 12.0);
  EXPECT_EQ(kept->GetFieldData()->GetArray("FixedSites")->GetTuple1(0), 8.0);
  long long boundary, nonManifold, outside;
  edgeCounts(kept, boundary, nonManifold);
  EXPECT_EQ(boundary, 0);
  EXPECT_EQ(nonManifold, 0);
  trianglesInAFace(kept, outside);
  EXPECT_EQ(outside, 0);

  f->SetFeatureAngle(0.0);
  f->Update();
  EXPECT_EQ(f->GetOutput()->GetFieldData()->GetArray("FeatureLines")->GetTuple1(0), 0.0);
  trianglesInAFace(f->GetOutput(), outside);
  EXPECT_GT(outside, 0);
}

TEST(CCVTRemesher, SliverPolygonsAreTriangulated)
{
  // Caps that VTK's ear cutting rejects: the hole filling takes over.
  double area = 0.0, volume = 0.0;
  vtkSmartPointer<vtkPolyData> input = sliverPrism(area, volume);
  vtkNew<vtkCCVTRemesher> f;
  f->SetInputData(input);
  f->SetNumberOfSites(300);
  f->SetMaximumNumberOfIterations(30);
  f->Update();
  ASSERT_EQ(f->GetOutput()->GetNumberOfPoints(), 300);
  EXPECT_NEAR(arraySum(f->GetOutput()->GetPointData()->GetArray("Mass")), area, 1e-9 * area);
}

TEST(CCVTRemesher, OpenSurfaceKeepsItsHoles)
{
  // The unit square with two square holes, as triangles in z = 0.
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> polys;
  const int k = 10;
  for (int j = 0; j <= k; ++j)
  {
    for (int i = 0; i <= k; ++i)
    {
      points->InsertNextPoint(static_cast<double>(i) / k, static_cast<double>(j) / k, 0.0);
    }
  }
  for (int j = 0; j < k; ++j)
  {
    for (int i = 0; i < k; ++i)
    {
      if ((i >= 2 && i < 4 && j >= 2 && j < 4) || (i >= 6 && i < 8 && j >= 6 && j < 8))
      {
        continue;
      }
      const vtkIdType a = j * (k + 1) + i, b = a + 1, c = a + k + 1, d = c + 1;
      const vtkIdType t1[3] = { a, b, d }, t2[3] = { a, d, c };
      polys->InsertNextCell(3, t1);
      polys->InsertNextCell(3, t2);
    }
  }
  vtkNew<vtkPolyData> input;
  input->SetPoints(points);
  input->SetPolys(polys);
  vtkNew<vtkCCVTRemesher> f;
  f->SetInputData(input);
  f->SetNumberOfSites(600);
  f->SetMaximumNumberOfIterations(50);
  f->Update();
  long long boundary, nonManifold;
  edgeCounts(f->GetOutput(), boundary, nonManifold);
  EXPECT_EQ(nonManifold, 0);
  EXPECT_GT(boundary, 0);
  const std::string report =
    f->GetOutput()->GetFieldData()->GetAbstractArray("MeshReport")->GetVariantValue(0).ToString();
  EXPECT_NE(report.find("3 boundary loops"), std::string::npos) << report;
  EXPECT_NEAR(arraySum(f->GetOutput()->GetPointData()->GetArray("Mass")), 1.0 - 8.0 / 100.0, 1e-9);
}

TEST(CCVTRemesher, SitesFromInputVerticesOrGivenPoints)
{
  vtkSmartPointer<vtkPolyData> input = bunny();
  vtkNew<vtkCCVTRemesher> f;
  f->SetInputData(input);
  f->UseInputVerticesAsSitesOn();
  f->SetCornerAngle(0.0);
  f->SetMaximumNumberOfIterations(5);
  f->Update();
  EXPECT_EQ(f->GetOutput()->GetNumberOfPoints(), input->GetNumberOfPoints());

  vtkNew<vtkPolyData> sites;
  vtkNew<vtkPoints> p;
  for (vtkIdType i = 0; i < 300; ++i)
  {
    // Points near the bunny (off its vertices), projected onto it by the filter.
    double q[3];
    input->GetPoint(6 * i, q);
    p->InsertNextPoint(q[0] + 0.01, q[1] + 0.02, q[2] - 0.01);
  }
  sites->SetPoints(p);
  vtkNew<vtkCCVTRemesher> g;
  g->SetInputData(input);
  g->SetInitialSitesData(sites);
  g->SetMaximumNumberOfIterations(30);
  g->Update();
  EXPECT_EQ(g->GetOutput()->GetNumberOfPoints(), 300);
}

TEST(CCVTRemesher, DensityArrayGathersSites)
{
  // rho = 1 + 9 (z + 1) / 2 on a cube-shaped sphere stand-in: the cube [0,1]^3
  // with rho growing along z; the upper half must get more sites.
  vtkSmartPointer<vtkPolyData> input = cube(8, false);
  vtkNew<vtkDoubleArray> rho;
  rho->SetName("rho");
  for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
  {
    rho->InsertNextValue(1.0 + 15.0 * input->GetPoint(i)[2]);
  }
  input->GetPointData()->AddArray(rho);
  vtkNew<vtkCCVTRemesher> f;
  f->SetInputData(input);
  f->SetDensityArrayName("rho");
  f->SetNumberOfSites(500);
  f->SetMaximumNumberOfIterations(40);
  f->Update();
  int upper = 0;
  for (vtkIdType i = 0; i < f->GetOutput()->GetNumberOfPoints(); ++i)
  {
    upper += f->GetOutput()->GetPoint(i)[2] > 0.5;
  }
  EXPECT_GT(upper, 300);
  // Masses sum to \int rho = 6 + 15 \int z = 6 + 15 * 3 (faces: z = 1 area 1, z = 0, four sides 1/2).
  EXPECT_NEAR(arraySum(f->GetOutput()->GetPointData()->GetArray("Mass")), 6.0 + 15.0 * 3.0, 1e-9);
}

TEST(CCVTRemesher, ProgressAbortAndDeterminism)
{
  vtkSmartPointer<vtkPolyData> input = bunny();
  vtkNew<vtkCCVTRemesher> f;
  f->SetInputData(input);
  f->SetNumberOfSites(500);
  f->SetMaximumNumberOfIterations(200);
  f->SetRelativeGradientTolerance(0.0);
  int calls = 0;
  vtkNew<vtkCallbackCommand> progress;
  progress->SetClientData(&calls);
  progress->SetCallback([](vtkObject* caller, unsigned long, void* data, void*) {
    int& n = *static_cast<int*>(data);
    if (++n == 5)
    {
      static_cast<vtkCCVTRemesher*>(caller)->SetAbortExecute(1);
    }
  });
  f->AddObserver(vtkCommand::ProgressEvent, progress);
  f->Update();
  EXPECT_GE(calls, 5);
  EXPECT_LT(f->GetHistoryOutput()->GetNumberOfRows(), 20);
  EXPECT_EQ(f->GetOutput()->GetNumberOfPoints(), 500);

  vtkNew<vtkCCVTRemesher> a, b;
  for (vtkCCVTRemesher* r : { a.Get(), b.Get() })
  {
    r->SetInputData(input);
    r->SetNumberOfSites(400);
    r->SetRandomSeed(77);
    r->SetMaximumNumberOfIterations(20);
    r->Update();
  }
  ASSERT_EQ(a->GetOutput()->GetNumberOfPoints(), b->GetOutput()->GetNumberOfPoints());
  for (vtkIdType i = 0; i < a->GetOutput()->GetNumberOfPoints(); ++i)
  {
    double p[3], q[3];
    a->GetOutput()->GetPoint(i, p);
    b->GetOutput()->GetPoint(i, q);
    EXPECT_TRUE(p[0] == q[0] && p[1] == q[1] && p[2] == q[2]);
  }
}

TEST(CCVTRemesher, PropertiesAndPrintSelf)
{
  vtkNew<vtkCCVTRemesher> f;
  EXPECT_EQ(f->GetMethod(), vtkCCVTRemesher::LBFGS);
  EXPECT_STREQ(f->GetMethodAsString(), "LBFGS");
  EXPECT_EQ(f->GetNumberOfSites(), 1000);
  EXPECT_FALSE(f->GetUseInputVerticesAsSites());
  EXPECT_EQ(f->GetMaximumNumberOfIterations(), 100);
  EXPECT_EQ(f->GetGradientTolerance(), 0.0);
  EXPECT_EQ(f->GetRelativeGradientTolerance(), 1e-3);
  EXPECT_EQ(f->GetLBFGSMemory(), 7);
  EXPECT_EQ(f->GetRandomSeed(), 0u);
  EXPECT_EQ(f->GetDensityArrayName(), nullptr);
  EXPECT_EQ(f->GetCornerAngle(), 45.0);
  EXPECT_EQ(f->GetFeatureAngle(), 45.0);
  f->SetMethod(7);
  EXPECT_EQ(f->GetMethod(), vtkCCVTRemesher::LBFGS);
  f->SetMethodToLloyd();
  EXPECT_STREQ(f->GetMethodAsString(), "Lloyd");
  f->SetLBFGSMemory(0);
  EXPECT_EQ(f->GetLBFGSMemory(), 1);
  std::ostringstream os;
  f->Print(os);
  for (const char* name : { "Method", "NumberOfSites", "UseInputVerticesAsSites", "RandomSeed",
         "MaximumNumberOfIterations", "GradientTolerance", "RelativeGradientTolerance",
         "LBFGSMemory", "DensityArrayName", "CornerAngle", "FeatureAngle" })
  {
    EXPECT_NE(os.str().find(std::string(name) + ":"), std::string::npos) << name;
  }
  EXPECT_EQ(f->GetNumberOfOutputPorts(), 3);
}

TEST(CCVTRemesher, BadInputs)
{
  vtkNew<vtkCCVTRemesher> f;
  vtkNew<vtkPolyData> empty;
  f->SetInputData(empty);
  expectFailure(f, { "empty" });

  // Lines only.
  vtkNew<vtkPolyData> lines;
  vtkNew<vtkPoints> lp;
  lp->InsertNextPoint(0, 0, 0);
  lp->InsertNextPoint(1, 0, 0);
  lp->InsertNextPoint(1, 1, 0);
  vtkNew<vtkCellArray> lc;
  const vtkIdType line[3] = { 0, 1, 2 };
  lc->InsertNextCell(3, line);
  lines->SetPoints(lp);
  lines->SetLines(lc);
  f->SetInputData(lines);
  expectFailure(f, { "no polygons" });

  // NaN coordinates.
  vtkSmartPointer<vtkPolyData> nan = bunny();
  nan->GetPoints()->SetPoint(10, std::nan(""), 0, 0);
  f->SetInputData(nan);
  expectFailure(f, { "non-finite" });

  // A non-manifold edge: a fin glued to the bunny.
  vtkSmartPointer<vtkPolyData> fin = bunny();
  {
    vtkIdType n;
    const vtkIdType* ids;
    fin->GetPolys()->GetCellAtId(0, n, ids);
    const vtkIdType a = ids[0], b = ids[1];
    double p[3];
    fin->GetPoint(a, p);
    const vtkIdType c = fin->GetPoints()->InsertNextPoint(p[0] + 1, p[1] + 1, p[2] + 1);
    const vtkIdType t[3] = { a, b, c };
    fin->GetPolys()->InsertNextCell(3, t);
  }
  f->SetInputData(fin);
  expectFailure(f, { "non-manifold edge" });

  // Bad parameters on a good surface.
  vtkSmartPointer<vtkPolyData> good = bunny();
  f->SetInputData(good);
  f->SetNumberOfSites(0);
  expectFailure(f, { "NumberOfSites" });
  f->SetNumberOfSites(2000000000);
  expectFailure(f, { "number of sites" });
  f->SetNumberOfSites(100);
  f->SetDensityArrayName("missing");
  expectFailure(f, { "no point array named 'missing'" });
  vtkNew<vtkDoubleArray> negative;
  negative->SetName("negative");
  negative->SetNumberOfTuples(good->GetNumberOfPoints());
  negative->Fill(-1.0);
  good->GetPointData()->AddArray(negative);
  f->SetDensityArrayName("negative");
  expectFailure(f, { "> 0" });
  vtkNew<vtkDoubleArray> vector;
  vector->SetName("vector");
  vector->SetNumberOfComponents(3);
  vector->SetNumberOfTuples(good->GetNumberOfPoints());
  vector->Fill(1.0);
  good->GetPointData()->AddArray(vector);
  f->SetDensityArrayName("vector");
  expectFailure(f, { "components" });

  // Feature angles outside [0, 180] degrees.
  f->SetDensityArrayName(nullptr);
  for (double angle : { -1.0, 200.0, std::nan("") })
  {
    f->SetFeatureAngle(angle);
    expectFailure(f, { "FeatureAngle must be between 0 and 180" });
  }
  f->SetFeatureAngle(45.0);

  // Given sites: none, or one with a NaN coordinate.
  vtkNew<vtkPolyData> noSites;
  noSites->SetPoints(vtkNew<vtkPoints>());
  f->SetInitialSitesData(noSites);
  expectFailure(f, { "have no points" });
  vtkNew<vtkPolyData> nanSites;
  vtkNew<vtkPoints> nanPoints;
  nanPoints->InsertNextPoint(0.0, 0.0, 0.0);
  nanPoints->InsertNextPoint(std::nan(""), 0.0, 0.0);
  nanSites->SetPoints(nanPoints);
  f->SetInitialSitesData(nanSites);
  expectFailure(f, { "initial site 1 has a non-finite coordinate" });
  f->SetInitialSitesConnection(nullptr);

  // Fixed, it works again.
  f->SetMaximumNumberOfIterations(5);
  f->Update();
  EXPECT_EQ(f->GetOutput()->GetNumberOfPoints(), 100);
}
