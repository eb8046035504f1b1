// vtkCVTFilter's stopping rule (ToleranceMode): the default SCALED_TOLERANCE
// is exactly the paper's |grad F| <= 1e-7 on [-1,1]^d with rho = 1, states
// its bound GradientTolerance (M L) / (M_0 L_0), and gives the same run in
// any units: the same domain, sites and density scaled by 1e-3 or 1e3 (and
// rho by a constant) stop after the same iterations at the scaled sites,
// where the absolute rule stops at once or runs out of iterations.
#include "vtkCVTFilter.h"

#include "CVTFilterTestUtilities.h"
#include "CVTFilterVolumeUtilities.h"

#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkPointData.h"
#include "vtkStringArray.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace cvttest;

namespace
{

double fieldNumber(vtkCVTFilter* f, const char* name)
{
  vtkDataArray* a = f->GetOutputDataObject(0)->GetFieldData()->GetArray(name);
  EXPECT_NE(a, nullptr) << "no field data " << name;
  return a ? a->GetTuple1(0) : NAN;
}

std::string fieldString(vtkCVTFilter* f, const char* name)
{
  auto* a = vtkStringArray::SafeDownCast(
    f->GetOutputDataObject(0)->GetFieldData()->GetAbstractArray(name));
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

// A copy of `data` with every point times `s` and the point array "rho"
// (if any) times `c`.
template <typename T>
vtkSmartPointer<T> scaled(T* data, double s, double c = 1.0)
{
  auto copy = vtkSmartPointer<T>::New();
  copy->DeepCopy(data);
  vtkPoints* points = copy->GetPoints();
  for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i)
  {
    double p[3];
    points->GetPoint(i, p);
    points->SetPoint(i, s * p[0], s * p[1], s * p[2]);
  }
  if (vtkDataArray* rho = copy->GetPointData()->GetArray("rho"))
  {
    for (vtkIdType i = 0; i < rho->GetNumberOfTuples(); ++i)
    {
      rho->SetTuple1(i, c * rho->GetTuple1(i));
    }
  }
  return copy;
}

// The point array "rho" = 1 + x / 3 + y^2 / 9 (at the points as they are).
template <typename T>
void addDensity(T* data)
{
  vtkNew<vtkDoubleArray> rho;
  rho->SetName("rho");
  for (vtkIdType i = 0; i < data->GetNumberOfPoints(); ++i)
  {
    const double* p = data->GetPoint(i);
    rho->InsertNextValue(1.0 + p[0] / 3.0 + p[1] * p[1] / 9.0);
  }
  data->GetPointData()->AddArray(rho);
}

// An L-shaped domain of area 5 with a square hole of area 1/4: non-convex,
// with a hole, and away from the reference square's size.
vtkSmartPointer<vtkPolyData> lShape()
{
  vtkSmartPointer<vtkPolyData> domain = polygons({ { { 0, 0 }, { 3, 0 }, { 3, 1 }, { 1, 1 },
                                                     { 1, 3 }, { 0, 3 } },
    { { 0.25, 0.25 }, { 0.25, 0.75 }, { 0.75, 0.75 }, { 0.75, 0.25 } } });
  addDensity(domain.Get());
  return domain;
}

// The random initial sites the filter draws on `domain` (its output after
// 0 iterations).
vtkSmartPointer<vtkPolyData> randomSitesOf(vtkDataObject* domain, vtkIdType n, const char* density)
{
  vtkNew<vtkCVTFilter> f;
  f->SetInputData(domain);
  f->SetDensityArrayName(density);
  f->SetNumberOfSites(n);
  f->SetRandomSeed(5);
  f->SetMaximumNumberOfIterations(0);
  f->SetComputeStability(0);
  f->Update();
  auto sites = vtkSmartPointer<vtkPolyData>::New();
  sites->DeepCopy(f->GetSitesOutput());
  return sites;
}

struct RunResult
{
  int Iterations = -1;
  std::string Stop;
  double Energy = NAN;
  double GradientNorm = NAN;
  double Bound = NAN;
  std::vector<double> Sites;
};

RunResult runOn(vtkDataObject* domain, vtkPolyData* sites, int method, int mode,
  const char* density, int budget = 1000)
{
  vtkNew<vtkCVTFilter> f;
  f->SetInputData(domain);
  f->SetInitialSitesData(sites);
  f->SetDensityArrayName(density);
  f->SetMethod(method);
  f->SetToleranceMode(mode);
  f->SetMaximumNumberOfIterations(budget);
  f->SetComputeStability(0);
  RunResult r;
  run(f);
  r.Iterations = static_cast<int>(fieldNumber(f, "Iterations"));
  r.Stop = fieldString(f, "StopReason");
  r.Energy = fieldNumber(f, "Energy");
  r.GradientNorm = fieldNumber(f, "GradientNorm");
  r.Bound = fieldNumber(f, "EffectiveGradientTolerance");
  EXPECT_EQ(r.Bound, f->GetEffectiveGradientTolerance());
  vtkPolyData* out = f->GetSitesOutput();
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    const double* p = out->GetPoint(i);
    r.Sites.insert(r.Sites.end(), p, p + 3);
  }
  return r;
}

// The run on the domain scaled by s with rho times c is the reference run
// in other units: the same iterations and stop, sites times s, F times
// c s^(d+2), the bound times c s^(d+1).
void expectSameRunInOtherUnits(const RunResult& reference, const RunResult& other, double s,
  double c, int d, double siteTolerance)
{
  EXPECT_EQ(other.Iterations, reference.Iterations);
  EXPECT_EQ(other.Stop, reference.Stop);
  const double energyFactor = c * std::pow(s, d + 2), gradientFactor = c * std::pow(s, d + 1);
  EXPECT_NEAR(other.Energy / energyFactor, reference.Energy, 1e-9 * reference.Energy);
  EXPECT_NEAR(other.Bound / gradientFactor, reference.Bound, 1e-12 * reference.Bound);
  if (other.Stop == "gradient tolerance reached")
  {
    EXPECT_LE(other.GradientNorm, other.Bound);
  }
  ASSERT_EQ(other.Sites.size(), reference.Sites.size());
  double largest = 0.0;
  for (std::size_t k = 0; k < reference.Sites.size(); ++k)
  {
    largest = std::max(largest, std::abs(other.Sites[k] / s - reference.Sites[k]));
  }
  EXPECT_LE(largest, siteTolerance) << "scale " << s << ", density factor " << c;
}

} // namespace

TEST(CVTFilterTolerance, DefaultIsScaled)
{
  vtkNew<vtkCVTFilter> f;
  EXPECT_EQ(f->GetToleranceMode(), vtkCVTFilter::SCALED_TOLERANCE);
  EXPECT_STREQ(f->GetToleranceModeAsString(), "Scaled");
  EXPECT_EQ(f->GetGradientTolerance(), 1e-7);
  EXPECT_EQ(f->GetEffectiveGradientTolerance(), 0.0); // no update yet
  f->SetToleranceModeToAbsolute();
  EXPECT_EQ(f->GetToleranceMode(), vtkCVTFilter::ABSOLUTE_TOLERANCE);
  EXPECT_STREQ(f->GetToleranceModeAsString(), "Absolute");
  f->SetToleranceMode(7); // clamped
  EXPECT_EQ(f->GetToleranceMode(), vtkCVTFilter::SCALED_TOLERANCE);
  f->SetToleranceMode(-1);
  EXPECT_EQ(f->GetToleranceMode(), vtkCVTFilter::ABSOLUTE_TOLERANCE);
}

TEST(CVTFilterTolerance, ReferenceSquareAndCubeKeepThePapersCriterion)
{
  // On [-1,1]^d with rho = 1 the scaled bound is exactly 1e-7, so the run is
  // the absolute rule's, bit for bit.
  vtkSmartPointer<vtkPolyData> square2 = polygons({ square(-1, -1, 2) });
  vtkSmartPointer<vtkPolyData> cube = boxSurface(-1.0, 1.0);
  for (vtkDataObject* domain : { static_cast<vtkDataObject*>(square2.Get()),
         static_cast<vtkDataObject*>(cube.Get()) })
  {
    const bool planar = domain == square2.Get();
    vtkSmartPointer<vtkPolyData> sites = randomSitesOf(domain, planar ? 40 : 20, nullptr);
    const RunResult absolute =
      runOn(domain, sites, vtkCVTFilter::LBFGS, vtkCVTFilter::ABSOLUTE_TOLERANCE, nullptr);
    const RunResult scaledRun =
      runOn(domain, sites, vtkCVTFilter::LBFGS, vtkCVTFilter::SCALED_TOLERANCE, nullptr);
    EXPECT_EQ(absolute.Bound, 1e-7);
    EXPECT_EQ(scaledRun.Bound, 1e-7) << (planar ? "square" : "cube");
    EXPECT_EQ(scaledRun.Stop, "gradient tolerance reached");
    EXPECT_EQ(scaledRun.Iterations, absolute.Iterations);
    EXPECT_EQ(scaledRun.Energy, absolute.Energy);
    EXPECT_EQ(scaledRun.Sites, absolute.Sites);
  }
}

TEST(CVTFilterTolerance, BoundIsGradientToleranceTimesMassTimesSize)
{
  // [0,3]^2 with rho given at the corners, linear on the domain's two
  // triangles: M by hand, L = 3.
  vtkSmartPointer<vtkPolyData> domain = polygons({ square(0, 0, 3) });
  addDensity(domain.Get());
  vtkDataArray* rho = domain->GetPointData()->GetArray("rho");
  // Corners (0,0), (3,0), (3,3), (0,3): rho 1, 2, 3, 2. Either diagonal
  // splits the square into two triangles of area 9/2 whose vertex means add
  // up to the same: M = 9/2 (1 + 2 + 3)/3 + 9/2 (1 + 3 + 2)/3 = 18.
  ASSERT_EQ(rho->GetTuple1(0) + rho->GetTuple1(2), rho->GetTuple1(1) + rho->GetTuple1(3));
  const double mass = 18.0, length = 3.0;
  vtkNew<vtkCVTFilter> f;
  f->SetInputData(domain);
  f->SetDensityArrayName("rho");
  f->SetNumberOfSites(25);
  f->SetGradientTolerance(2e-7);
  f->SetComputeStability(0);
  run(f);
  EXPECT_NEAR(f->GetEffectiveGradientTolerance(), 2e-7 * mass * length / 8.0, 1e-13 * 2e-7);
  EXPECT_EQ(fieldString(f, "StopReason"), "gradient tolerance reached");
  EXPECT_LE(fieldNumber(f, "GradientNorm"), f->GetEffectiveGradientTolerance());

  // A volume: [0,2]^3 has M L = 8 * 2 = 16 = M_0 L_0 (the reference cube
  // moved), [0,4]^3 sixteen times that.
  for (const double side : { 2.0, 4.0 })
  {
    vtkNew<vtkCVTFilter> g;
    g->SetInputData(boxSurface(0.0, side));
    g->SetNumberOfSites(10);
    g->SetMaximumNumberOfIterations(0);
    g->SetComputeStability(0);
    run(g);
    const double volume = side * side * side;
    EXPECT_NEAR(g->GetEffectiveGradientTolerance(), 1e-7 * volume * side / 16.0, 1e-20 * volume);
  }
}

TEST(CVTFilterTolerance, PlanarRunIsTheSameInAnyUnitsOfLengthAndDensity)
{
  vtkSmartPointer<vtkPolyData> domain = lShape();
  vtkSmartPointer<vtkPolyData> sites = randomSitesOf(domain, 40, "rho");
  for (int method : { vtkCVTFilter::LBFGS, vtkCVTFilter::PLBFGS, vtkCVTFilter::LLOYD })
  {
    const RunResult reference =
      runOn(domain, sites, method, vtkCVTFilter::SCALED_TOLERANCE, "rho");
    if (method != vtkCVTFilter::LLOYD)
    {
      EXPECT_EQ(reference.Stop, "gradient tolerance reached");
    }
    for (const double s : { 1e-3, 1e3 })
    {
      for (const double c : { 1.0, 1e-3, 1e3 })
      {
        const RunResult other = runOn(scaled(domain.Get(), s, c), scaled(sites.Get(), s), method,
          vtkCVTFilter::SCALED_TOLERANCE, "rho");
        expectSameRunInOtherUnits(reference, other, s, c, 2, 1e-9);
      }
    }
  }
}

TEST(CVTFilterTolerance, LloydNewtonSwitchIsScaledToo)
{
  // Lloyd-Newton's Newton phase amplifies rounding (a change of units by
  // 1e3 rounds every coordinate, and its runs part after ~100 iterations),
  // so its units change by powers of two: exact in floating point, the run
  // must be the same bit for bit, switch included.
  vtkSmartPointer<vtkPolyData> domain = lShape();
  vtkSmartPointer<vtkPolyData> sites = randomSitesOf(domain, 40, "rho");
  const RunResult reference = runOn(
    domain, sites, vtkCVTFilter::LLOYD_NEWTON, vtkCVTFilter::SCALED_TOLERANCE, "rho");
  for (const double s : { 1.0 / 1024, 1024.0 })
  {
    for (const double c : { 1.0 / 64, 64.0 })
    {
      const RunResult other = runOn(scaled(domain.Get(), s, c), scaled(sites.Get(), s),
        vtkCVTFilter::LLOYD_NEWTON, vtkCVTFilter::SCALED_TOLERANCE, "rho");
      expectSameRunInOtherUnits(reference, other, s, c, 2, 0.0);
    }
  }
  // Under the absolute rule the small copy switches to Newton at once
  // (1/2 sum |x_i - c_i|^2 is 2^-20 times smaller) and runs otherwise.
  const RunResult absolute = runOn(scaled(domain.Get(), 1.0 / 1024),
    scaled(sites.Get(), 1.0 / 1024), vtkCVTFilter::LLOYD_NEWTON, vtkCVTFilter::ABSOLUTE_TOLERANCE,
    "rho");
  EXPECT_NE(absolute.Iterations, reference.Iterations);
}

TEST(CVTFilterTolerance, AbsoluteRuleDependsOnTheUnits)
{
  // The same problem as above under the absolute 1e-7: in small units it
  // stops at once, in large ones it runs out of iterations.
  vtkSmartPointer<vtkPolyData> domain = lShape();
  vtkSmartPointer<vtkPolyData> sites = randomSitesOf(domain, 40, "rho");
  const RunResult small = runOn(scaled(domain.Get(), 1e-3), scaled(sites.Get(), 1e-3),
    vtkCVTFilter::LBFGS, vtkCVTFilter::ABSOLUTE_TOLERANCE, "rho");
  EXPECT_EQ(small.Iterations, 0);
  EXPECT_EQ(small.Bound, 1e-7);
  const RunResult large = runOn(scaled(domain.Get(), 1e3), scaled(sites.Get(), 1e3),
    vtkCVTFilter::LBFGS, vtkCVTFilter::ABSOLUTE_TOLERANCE, "rho", 300);
  EXPECT_NE(large.Stop, "gradient tolerance reached");
  const RunResult scaledRun = runOn(scaled(domain.Get(), 1e3), scaled(sites.Get(), 1e3),
    vtkCVTFilter::LBFGS, vtkCVTFilter::SCALED_TOLERANCE, "rho", 300);
  EXPECT_EQ(scaledRun.Stop, "gradient tolerance reached");
  EXPECT_LT(scaledRun.Iterations, 300);
}

TEST(CVTFilterTolerance, VolumeRunIsTheSameInAnyUnitsOfLengthAndDensity)
{
  // Tetrahedra of [0,1]^3 carrying rho, and the unit cube as a closed
  // surface with rho = 1.
  vtkSmartPointer<vtkUnstructuredGrid> tetrahedra = boxTetrahedra(2);
  addDensity(tetrahedra.Get());
  vtkSmartPointer<vtkPolyData> sites = randomSitesOf(tetrahedra, 20, "rho");
  const RunResult reference = runOn(tetrahedra, sites, vtkCVTFilter::LBFGS,
    vtkCVTFilter::SCALED_TOLERANCE, "rho");
  EXPECT_EQ(reference.Stop, "gradient tolerance reached");
  for (const double s : { 1e-3, 1e3 })
  {
    for (const double c : { 1.0, 1e3 })
    {
      const RunResult other = runOn(scaled(tetrahedra.Get(), s, c), scaled(sites.Get(), s),
        vtkCVTFilter::LBFGS, vtkCVTFilter::SCALED_TOLERANCE, "rho");
      expectSameRunInOtherUnits(reference, other, s, c, 3, 1e-9);
    }
  }

  vtkSmartPointer<vtkPolyData> cube = boxSurface();
  vtkSmartPointer<vtkPolyData> cubeSites = randomSitesOf(cube, 20, nullptr);
  const RunResult cubeReference =
    runOn(cube, cubeSites, vtkCVTFilter::LBFGS, vtkCVTFilter::SCALED_TOLERANCE, nullptr);
  for (const double s : { 1e-3, 1e3 })
  {
    const RunResult other = runOn(scaled(cube.Get(), s), scaled(cubeSites.Get(), s),
      vtkCVTFilter::LBFGS, vtkCVTFilter::SCALED_TOLERANCE, nullptr);
    expectSameRunInOtherUnits(cubeReference, other, s, 1.0, 3, 1e-9);
  }
}
