// Speed of the planar engine (issue 2 goals):
//  - one energy + gradient evaluation, the way optimizers call it: the sites
//    moved a little since the previous call, so the triangulation is
//    repaired, not rebuilt (Evaluate), and from scratch (EvaluateRebuild);
//  - the paper's Example 3 solved by L-BFGS(7) to |grad F| <= 1e-7;
//  - a non-convex domain with a long boundary, as maps have: a Koch
//    snowflake of level 6 (12,288 vertices) with two elliptic lakes; its
//    evaluation, and L-BFGS(7) to |grad F| <= 1e-7, where sites whose
//    centroids fall outside must come to rest on the coast.
// Thread count is the second argument of each benchmark (1 or 2).
//
//   cvt_benchmark_planarcvt [--benchmark_filter=...]
#include "Density/Density.h"
#include "Domain/PolygonDomain.h"
#include "Objective/PlanarCVTObjective.h"
#include "Optimization/OptimizerFactory.h"
#include "Sampling/RandomSites.h"
#include "Voronoi/RestrictedVoronoi2D.h"

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>

namespace
{
cvt::PolygonDomain octagon()
{
  cvt::PolygonLoop loop;
  for (int i = 0; i < 8; ++i)
  {
    loop.emplace_back(2.0 * std::cos(M_PI * i / 4), 2.0 * std::sin(M_PI * i / 4));
  }
  return cvt::PolygonDomain({ loop });
}

// Koch snowflake of the given level in the unit circle, counter-clockwise,
// with two elliptic holes.
cvt::PolygonDomain kochSnowflake(int level)
{
  cvt::PolygonLoop coast;
  for (int k = 0; k < 3; ++k)
  {
    const double a = M_PI / 2 - 2 * M_PI * k / 3; // clockwise corners ...
    coast.emplace_back(std::cos(a), std::sin(a));
  }
  for (int l = 0; l < level; ++l)
  {
    cvt::PolygonLoop next;
    for (std::size_t i = 0; i < coast.size(); ++i)
    {
      const cvt::Point2 a = coast[i], third = (coast[(i + 1) % coast.size()] - a) / 3.0;
      // ... so that the bump, a third turned by +60 degrees, points out.
      const cvt::Point2 bump(0.5 * third.x() - 0.5 * std::sqrt(3.0) * third.y(),
        0.5 * std::sqrt(3.0) * third.x() + 0.5 * third.y());
      next.insert(next.end(), { a, a + third, a + third + bump, a + 2.0 * third });
    }
    coast.swap(next);
  }
  std::reverse(coast.begin(), coast.end());
  std::vector<cvt::PolygonLoop> loops{ coast };
  for (const double y : { 0.3, -0.3 })
  {
    cvt::PolygonLoop lake;
    for (int k = 49; k >= 0; --k)
    {
      lake.emplace_back(0.3 * std::cos(2 * M_PI * k / 50), y + 0.1 * std::sin(2 * M_PI * k / 50));
    }
    loops.push_back(lake);
  }
  return cvt::PolygonDomain(loops);
}

void Evaluate(benchmark::State& state)
{
  tbb::global_control threads(
    tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(1)));
  const cvt::PolygonDomain domain = octagon();
  const Eigen::VectorXd x = cvt::randomSites(domain, cvt::Density(), state.range(0), 1);
  // A nearby configuration: alternating between the two makes every
  // evaluation repair the triangulation after a move.
  Eigen::VectorXd moved = x;
  for (Eigen::Index k = 0; k < x.size(); ++k)
  {
    moved[k] *= 1.0 - 1e-7 * ((k * 7919) % 13 - 6);
  }
  cvt::RestrictedVoronoi2D diagram(domain, cvt::Density());
  diagram.compute(x);
  Eigen::VectorXd gradient;
  bool flip = false;
  for (auto _ : state)
  {
    diagram.compute(flip ? x : moved);
    diagram.gradient(gradient);
    benchmark::DoNotOptimize(diagram.energy());
    flip = !flip;
  }
  state.counters["rebuilds"] = static_cast<double>(diagram.statistics().Rebuilds);
}
BENCHMARK(Evaluate)
  ->ArgsProduct({ { 2000, 100000, 1000000 }, { 1, 2 } })
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime();

void EvaluateRebuild(benchmark::State& state)
{
  tbb::global_control threads(
    tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(1)));
  const cvt::PolygonDomain domain = octagon();
  const Eigen::VectorXd x = cvt::randomSites(domain, cvt::Density(), state.range(0), 1);
  Eigen::VectorXd gradient;
  for (auto _ : state)
  {
    cvt::RestrictedVoronoi2D diagram(domain, cvt::Density());
    diagram.compute(x);
    diagram.gradient(gradient);
    benchmark::DoNotOptimize(diagram.energy());
  }
}
BENCHMARK(EvaluateRebuild)
  ->ArgsProduct({ { 2000, 100000 }, { 1 } })
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime();

// L-BFGS(7) to |grad F| <= 1e-7 (at most 1000 iterations) from `start`, once
// per benchmark iteration, each in a fresh objective.
void runLBFGS(benchmark::State& state, const cvt::PolygonDomain& domain, const Eigen::VectorXd& start)
{
  cvt::MethodParameters parameters;
  int iterations = 0;
  double gradientNorm = 0.0;
  for (auto _ : state)
  {
    cvt::PlanarCVTObjective objective(domain, cvt::Density(), start.size() / 2);
    Eigen::VectorXd x = start;
    const auto result = cvt::makeOptimizer(cvt::Method::LBFGS, parameters)->minimize(objective, x);
    iterations = result.final().Iteration;
    gradientNorm = result.final().GradientNorm;
  }
  state.counters["iterations"] = iterations;
  state.counters["grad_norm"] = gradientNorm;
}

void ExampleThreeLBFGS(benchmark::State& state)
{
  tbb::global_control threads(
    tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(0)));
  const cvt::PolygonDomain domain = octagon();
  runLBFGS(state, domain, cvt::randomSites(domain, cvt::Density(), 2000, 1));
}
BENCHMARK(ExampleThreeLBFGS)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void KochSnowflakeEvaluate(benchmark::State& state)
{
  const cvt::PolygonDomain domain = kochSnowflake(6);
  const Eigen::VectorXd x = cvt::randomSites(domain, cvt::Density(), 2000, 1);
  cvt::PlanarCVTObjective objective(domain, cvt::Density(), 2000);
  Eigen::VectorXd gradient;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(objective.evaluate(x, gradient));
  }
  state.counters["parts"] = static_cast<double>(domain.convexParts().size());
}
BENCHMARK(KochSnowflakeEvaluate)->Unit(benchmark::kMillisecond)->UseRealTime();

void KochSnowflakeLBFGS(benchmark::State& state)
{
  const cvt::PolygonDomain domain = kochSnowflake(6);
  runLBFGS(state, domain, cvt::randomSites(domain, cvt::Density(), 2000, 1));
}
BENCHMARK(KochSnowflakeLBFGS)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
} // namespace

BENCHMARK_MAIN();
