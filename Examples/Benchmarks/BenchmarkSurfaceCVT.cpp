// Speed of the surface engine (issue 5 goals), threads as the last argument:
//  - Evaluate: one constrained energy + gradient evaluation the way the
//    optimizers call it (sites moved a little since the previous call), on
//    sites already relaxed by 20 L-BFGS iterations: 25,000 sites on a
//    200,000-triangle surface (goal < 0.1 s with 2 threads) and 5,000 on
//    the bunny;
//  - RemeshBunny: the bunny to 5,000 vertices, to |grad F| reduced 1000x or
//    100 L-BFGS iterations (goal < 0.5 s with 2 threads), without and with
//    feature lines;
//  - Remesh25k: 25,000 vertices on the 200,000-triangle surface, 30 L-BFGS
//    iterations (goal < 5 s).
// The 200,000-triangle surface is a torus (500 x 200 quads) unless
// CVT_SURFACE_MESH names an OFF file (each triangle is split in 4 while
// the mesh has fewer than 150,000): BENCHMARKS.md has both, with
// libcgal-demo's armadillo (52,000 -> 208,000 triangles).
//
//   cvt_benchmark_surfacecvt [--benchmark_filter=...]
#include "Common/OffFile.h"

#include "Density/Density.h"
#include "Objective/SurfaceCVTObjective.h"
#include "Optimization/LBFGSOptimizer.h"
#include "Remesh/SurfaceRemesher.h"
#include "Sampling/SurfaceSites.h"

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>

namespace
{
using cvt::examples::OffMesh;

// Each triangle into four (edge midpoints shared).
OffMesh subdivide(const OffMesh& m)
{
  OffMesh s;
  s.Points = m.Points;
  std::map<std::pair<int, int>, int> midpoints;
  const auto midpoint = [&](int a, int b) {
    const std::pair<int, int> key(std::min(a, b), std::max(a, b));
    const auto found = midpoints.find(key);
    if (found != midpoints.end())
    {
      return found->second;
    }
    s.Points.push_back(0.5 * (m.Points[a] + m.Points[b]));
    return midpoints[key] = static_cast<int>(s.Points.size()) - 1;
  };
  for (const cvt::Triangle& t : m.Triangles)
  {
    const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
    s.Triangles.push_back({ t[0], ab, ca });
    s.Triangles.push_back({ t[1], bc, ab });
    s.Triangles.push_back({ t[2], ca, bc });
    s.Triangles.push_back({ ab, bc, ca });
  }
  return s;
}

OffMesh torus(int around, int along, double major = 1.0, double minor = 0.35)
{
  OffMesh m;
  for (int j = 0; j < along; ++j)
  {
    for (int i = 0; i < around; ++i)
    {
      const double u = 2.0 * M_PI * i / around, v = 2.0 * M_PI * j / along;
      m.Points.emplace_back((major + minor * std::cos(v)) * std::cos(u),
        (major + minor * std::cos(v)) * std::sin(u), minor * std::sin(v));
    }
  }
  for (int j = 0; j < along; ++j)
  {
    for (int i = 0; i < around; ++i)
    {
      const int a = j * around + i, b = j * around + (i + 1) % around;
      const int c = ((j + 1) % along) * around + i, d = ((j + 1) % along) * around + (i + 1) % around;
      m.Triangles.push_back({ a, b, d });
      m.Triangles.push_back({ a, d, c });
    }
  }
  return m;
}

const cvt::SurfaceDomain& largeSurface()
{
  static const cvt::SurfaceDomain domain = [] {
    OffMesh mesh;
    if (const char* path = std::getenv("CVT_SURFACE_MESH"))
    {
      mesh = cvt::examples::readOffFile(path);
      while (mesh.Triangles.size() < 150000)
      {
        mesh = subdivide(mesh);
      }
    }
    else
    {
      mesh = torus(500, 200);
    }
    return cvt::SurfaceDomain::fromTriangles(mesh.Points, mesh.Triangles);
  }();
  return domain;
}

const cvt::SurfaceDomain& bunny()
{
  static const cvt::SurfaceDomain domain = [] {
    const OffMesh mesh = cvt::examples::readOffFile(std::string(VTKCVT_TEST_DATA_DIR) + "/bunny.off");
    return cvt::SurfaceDomain::fromTriangles(mesh.Points, mesh.Triangles);
  }();
  return domain;
}

void Evaluate(benchmark::State& state, const cvt::SurfaceDomain& domain)
{
  tbb::global_control threads(
    tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(1)));
  const cvt::SurfaceSites sites = cvt::randomSurfaceSites(domain, cvt::Density(), state.range(0), 1);
  cvt::SurfaceCVTObjective objective(domain, cvt::Density(), sites.Constraints);
  Eigen::VectorXd x = sites.Positions, g;
  cvt::LBFGSOptimizer relax(7);
  relax.setMaximumIterations(20);
  relax.setGradientTolerance(0.0);
  relax.minimize(objective, x);
  // A nearby configuration on the surface, as after a line-search step.
  Eigen::VectorXd moved = x;
  const double step = 1e-3 * std::sqrt(domain.area() / static_cast<double>(state.range(0)));
  for (Eigen::Index k = 0; k < moved.size(); ++k)
  {
    moved[k] += step * std::sin(0.7 * static_cast<double>(k));
  }
  objective.retract(moved);
  objective.evaluate(x, g);
  bool flip = false;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(objective.evaluate(flip ? x : moved, g));
    flip = !flip;
  }
  const cvt::RestrictedVoronoiSurface::Statistics& s = objective.diagram().statistics();
  state.counters["triangles"] = static_cast<double>(domain.numberOfTriangles());
  state.counters["pieces"] = static_cast<double>(s.Pieces);
  state.counters["list_rebuilds"] = static_cast<double>(s.ListRebuilds);
  state.counters["lists_built"] = static_cast<double>(s.ListsBuilt);
  state.counters["list_entries"] = static_cast<double>(s.ListEntries);
  state.counters["wide_searches"] = static_cast<double>(s.WideSearches);
  state.counters["evaluations"] = static_cast<double>(s.Evaluations);
}

void EvaluateLarge(benchmark::State& state)
{
  Evaluate(state, largeSurface());
}
BENCHMARK(EvaluateLarge)->ArgsProduct({ { 25000 }, { 1, 2 } })->Unit(benchmark::kMillisecond)->UseRealTime();

void EvaluateBunny(benchmark::State& state)
{
  Evaluate(state, bunny());
}
BENCHMARK(EvaluateBunny)->ArgsProduct({ { 5000 }, { 1, 2 } })->Unit(benchmark::kMillisecond)->UseRealTime();

void Remesh(benchmark::State& state, const cvt::SurfaceDomain& domain, int iterations, double relative,
  double featureAngle = cvt::SurfaceRemeshParameters::DefaultFeatureAngle)
{
  tbb::global_control threads(
    tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(1)));
  cvt::SurfaceRemeshParameters parameters;
  parameters.NumberOfSites = state.range(0);
  parameters.MaximumIterations = iterations;
  parameters.RelativeGradientTolerance = relative;
  parameters.CornerDefect = M_PI / 4;
  parameters.FeatureAngle = featureAngle;
  cvt::SurfaceRemeshResult result;
  for (auto _ : state)
  {
    result = cvt::remeshSurface(domain, cvt::Density(), parameters);
  }
  state.counters["iterations"] = result.Optimization.final().Iteration;
  state.counters["evaluations"] = static_cast<double>(result.Optimization.final().Evaluations);
  state.counters["gradient_reduction"] =
    result.Optimization.History.front().GradientNorm / result.Optimization.final().GradientNorm;
  state.counters["closed_manifold"] = result.Mesh.isClosedManifold() ? 1 : 0;
}

// The last argument is the feature angle in degrees: 0 is the issue's
// case (one optimization of at most 100 iterations); with the default 45,
// the bunny's few sharp edges make feature lines and the sites that reach
// them take a second round of at most 30 iterations.
void RemeshBunny(benchmark::State& state)
{
  Remesh(state, bunny(), 100, 1e-3, static_cast<double>(state.range(2)) * M_PI / 180.0);
}
BENCHMARK(RemeshBunny)->ArgsProduct({ { 5000 }, { 1, 2 }, { 0, 45 } })->Unit(benchmark::kMillisecond)->UseRealTime();

void Remesh25k(benchmark::State& state)
{
  Remesh(state, largeSurface(), 30, 0.0);
}
BENCHMARK(Remesh25k)->ArgsProduct({ { 25000 }, { 1, 2 } })->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
} // namespace

BENCHMARK_MAIN();
