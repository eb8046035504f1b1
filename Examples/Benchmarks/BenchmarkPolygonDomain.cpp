// Benchmarks of the planar domain's hot paths (called for every site at
// every energy evaluation by the restricted Voronoi diagram) and of the
// initial-site sampler.
//   build/Examples/Benchmarks/cvt_benchmark_polygondomain [--benchmark_filter=...]
#include "Density/Density.h"
#include "Domain/PolygonDomain.h"
#include "Common/Random.h"
#include "Sampling/RandomSites.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

namespace
{

const double Pi = 3.14159265358979323846;

cvt::PolygonLoop regularPolygon(int n, double radius)
{
  cvt::PolygonLoop loop;
  for (int k = 0; k < n; ++k)
  {
    loop.emplace_back(radius * std::cos(2 * Pi * k / n), radius * std::sin(2 * Pi * k / n));
  }
  return loop;
}

/// A smooth wiggly non-convex loop with n vertices (radius 1 +- 0.3, 37 waves).
cvt::PolygonLoop wigglyLoop(int n)
{
  cvt::PolygonLoop loop;
  for (int k = 0; k < n; ++k)
  {
    const double a = 2 * Pi * k / n;
    const double r = 1.0 + 0.3 * std::sin(37 * a);
    loop.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return loop;
}

std::vector<cvt::PolygonLoop> southAfrica()
{
  std::ifstream in(VTKCVT_TEST_DATA_DIR "/SouthAfrica.txt");
  std::vector<cvt::PolygonLoop> loops;
  std::string line;
  while (std::getline(in, line))
  {
    if (line.empty() || line[0] == '#')
    {
      continue;
    }
    std::istringstream fields(line);
    std::string first;
    fields >> first;
    if (first == "loop")
    {
      loops.emplace_back();
      continue;
    }
    double y = 0;
    fields >> y;
    loops.back().emplace_back(std::stod(first), y);
  }
  return loops;
}

const cvt::PolygonDomain& domain(int which)
{
  static const cvt::PolygonDomain octagon({ regularPolygon(8, 2.0) });
  static const cvt::PolygonDomain africa(southAfrica());
  return which == 0 ? octagon : africa;
}

const char* domainName(int which)
{
  return which == 0 ? "octagon" : "south_africa";
}

std::vector<cvt::Point2> pointsInBox(const cvt::PolygonDomain& d, int n, std::uint64_t seed)
{
  cvt::RandomGenerator random(seed);
  std::vector<cvt::Point2> points;
  for (int i = 0; i < n; ++i)
  {
    points.emplace_back(random.uniform(d.lowerCorner().x(), d.upperCorner().x()),
      random.uniform(d.lowerCorner().y(), d.upperCorner().y()));
  }
  return points;
}

void BM_Contains(benchmark::State& state)
{
  const cvt::PolygonDomain& d = domain(static_cast<int>(state.range(0)));
  const std::vector<cvt::Point2> points = pointsInBox(d, 1 << 16, 1);
  std::size_t i = 0;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(d.contains(points[i++ & 0xffff]));
  }
  state.SetLabel(domainName(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_Contains)->Arg(0)->Arg(1);

/// Sites inside the domain (as the RVD sees them).
void BM_ContainsSites(benchmark::State& state)
{
  const cvt::PolygonDomain& d = domain(static_cast<int>(state.range(0)));
  const Eigen::VectorXd sites = cvt::randomSites(d, cvt::Density(), 1 << 16, 2);
  std::size_t i = 0;
  for (auto _ : state)
  {
    const std::size_t k = i++ & 0xffff;
    benchmark::DoNotOptimize(d.contains(cvt::Point2(sites[2 * k], sites[2 * k + 1])));
  }
  state.SetLabel(domainName(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_ContainsSites)->Arg(0)->Arg(1);

void BM_LocateTriangleNoHint(benchmark::State& state)
{
  const cvt::PolygonDomain& d = domain(static_cast<int>(state.range(0)));
  const std::vector<cvt::Point2> points = pointsInBox(d, 1 << 16, 3);
  std::size_t i = 0;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(d.locateTriangle(points[i++ & 0xffff]));
  }
  state.SetLabel(domainName(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_LocateTriangleNoHint)->Arg(0)->Arg(1);

/// Sites that moved a little since the last answer (the hint).
void BM_LocateTriangleWithHint(benchmark::State& state)
{
  const cvt::PolygonDomain& d = domain(static_cast<int>(state.range(0)));
  const int n = 1 << 16;
  const Eigen::VectorXd sites = cvt::randomSites(d, cvt::Density(), n, 4);
  std::vector<int> hint(n);
  for (int k = 0; k < n; ++k)
  {
    hint[k] = d.locateTriangle(cvt::Point2(sites[2 * k], sites[2 * k + 1]));
  }
  const double step = 1e-3 * (d.upperCorner() - d.lowerCorner()).norm();
  std::size_t i = 0;
  for (auto _ : state)
  {
    const std::size_t k = i++ & (n - 1);
    benchmark::DoNotOptimize(
      d.locateTriangle(cvt::Point2(sites[2 * k] + step, sites[2 * k + 1] - step), hint[k]));
  }
  state.SetLabel(domainName(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_LocateTriangleWithHint)->Arg(0)->Arg(1);

/// Query boxes of a Voronoi cell's size for N sites: side 2 sqrt(A / N).
void BM_PartsOverlapping(benchmark::State& state)
{
  const int which = static_cast<int>(state.range(0));
  const long long sites = state.range(1);
  const bool trianglesOnly = state.range(2) != 0;
  const cvt::PolygonDomain& d = domain(which);
  const Eigen::VectorXd centres = cvt::randomSites(d, cvt::Density(), 1 << 14, 5);
  const double half = std::sqrt(d.area() / double(sites));
  std::vector<int> parts;
  std::size_t i = 0, answers = 0, calls = 0;
  for (auto _ : state)
  {
    const std::size_t k = i++ & 0x3fff;
    const cvt::Point2 c(centres[2 * k], centres[2 * k + 1]);
    d.partsOverlapping(c - cvt::Point2(half, half), c + cvt::Point2(half, half), parts, trianglesOnly);
    answers += parts.size();
    ++calls;
  }
  state.counters["parts_per_query"] = double(answers) / double(calls);
  state.SetLabel(std::string(domainName(which)) + (trianglesOnly ? " triangles" : " convex parts") +
    ", " + std::to_string(d.convexParts(trianglesOnly).size()) + " parts");
}
BENCHMARK(BM_PartsOverlapping)
  ->Args({ 0, 2000, 0 })
  ->Args({ 1, 2000, 0 })
  ->Args({ 1, 1000000, 0 })
  ->Args({ 1, 2000, 1 })
  ->Args({ 1, 1000000, 1 });

/// Boxes of a Voronoi cell's size around random sites: how often clipping
/// can be skipped, and what asking costs.
void BM_ContainsBox(benchmark::State& state)
{
  const int which = static_cast<int>(state.range(0));
  const long long sites = state.range(1);
  const cvt::PolygonDomain& d = domain(which);
  const Eigen::VectorXd centres = cvt::randomSites(d, cvt::Density(), 1 << 14, 6);
  const double half = std::sqrt(d.area() / double(sites));
  std::size_t i = 0, yes = 0, calls = 0;
  for (auto _ : state)
  {
    const std::size_t k = i++ & 0x3fff;
    const cvt::Point2 c(centres[2 * k], centres[2 * k + 1]);
    yes += d.containsBox(c - cvt::Point2(half, half), c + cvt::Point2(half, half));
    ++calls;
  }
  state.counters["fraction_inside"] = double(yes) / double(calls);
  state.SetLabel(std::string(domainName(which)) + ", " + std::to_string(sites) + " sites");
}
BENCHMARK(BM_ContainsBox)->Args({ 0, 2000 })->Args({ 1, 2000 })->Args({ 1, 1000000 });

void BM_BuildDomain(benchmark::State& state)
{
  const int n = static_cast<int>(state.range(0));
  const std::vector<cvt::PolygonLoop> loops =
    n == 0 ? southAfrica() : std::vector<cvt::PolygonLoop>{ n == 8 ? regularPolygon(8, 2.0) : wigglyLoop(n) };
  std::size_t parts = 0;
  for (auto _ : state)
  {
    cvt::PolygonDomain d(loops);
    parts = d.convexParts().size();
    benchmark::DoNotOptimize(parts);
  }
  state.SetLabel((n == 0 ? std::string("south_africa") : std::to_string(n) + " vertices") + ", " +
    std::to_string(parts) + " parts");
}
BENCHMARK(BM_BuildDomain)->Arg(8)->Arg(0)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_RandomSites(benchmark::State& state)
{
  const long long n = state.range(0);
  const bool function = state.range(1) != 0;
  static const cvt::PolygonDomain hexagon({ regularPolygon(6, 2.0) });
  // Example 4's density (paper): a bump plus a small oscillation.
  const cvt::Density rho = function ? cvt::Density::function([](const Eigen::Vector3d& x) {
    const double s = std::sin(Pi * x.x()) * std::sin(Pi * x.y());
    return std::exp(-20 * (x.x() * x.x() + x.y() * x.y())) + 0.05 * s * s;
  })
                                    : cvt::Density();
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(cvt::randomSites(function ? hexagon : domain(0), rho, n, 7));
  }
  state.SetLabel(function ? "hexagon, Example 4 density" : "octagon, rho = 1");
}
BENCHMARK(BM_RandomSites)
  ->Args({ 2000, 0 })
  ->Args({ 1000000, 0 })
  ->Args({ 2000, 1 })
  ->Args({ 1000000, 1 })
  ->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
