// Reproduces Table IV of Liu et al. 2009 (§5.2): Lloyd–Newton against
// L-BFGS on 100 trials of 100 uniform random sites in [-1, 1]^2, rho = 1,
// terminated at |grad F| <= 0.5e-15. For each switch tolerance epsilon of
// Lloyd–Newton: the number of failures (the infinite loop of the §5.2 flow),
// of unstable and of stable CVTs (smallest Hessian eigenvalue, see
// Optimization/Stability.h), and the mean numbers of Lloyd and Newton
// iterations per trial; then the same for L-BFGS(7) and P-L-BFGS(7,20)
// (the paper: L-BFGS 100/100 stable in 116.98 iterations on average).
// Runs that end otherwise (iteration budget, rounding stagnation) are
// counted in a separate column and classified by stability all the same.
// Lloyd–Newton runs twice: epsilon compared with max_i |c_i - x_i| and with
// 1/2 sum_i |c_i - x_i|^2 (see LloydNewtonOptimizer.h).
//
//   cvt_paper_table4 [--trials N] [--sites N] [--threads T] [--max-iterations N]
#include "Common/Errors.h"
#include "Common/ProcessTime.h"
#include "Density/Density.h"
#include "Domain/PolygonDomain.h"
#include "Objective/PlanarCVTObjective.h"
#include "Optimization/LBFGSOptimizer.h"
#include "Optimization/LloydNewtonOptimizer.h"
#include "Optimization/OptimizerFactory.h"
#include "Optimization/Stability.h"
#include "Sampling/RandomSites.h"

#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <functional>
#include <memory>
#include <string>

using cvt::examples::cpuSeconds;

namespace
{
struct Row
{
  int Failures = 0;
  int Unstable = 0;
  int Stable = 0;
  int Other = 0; // ended neither converged nor by the loop failure
  int Degenerate = 0;
  double LloydIterations = 0.0;
  double NewtonIterations = 0.0;
  double Iterations = 0.0;
  double Seconds = 0.0;
};

/// Runs `trials` trials with the optimizer made by `make`, classifies the
/// results; `counts` reads (Lloyd, Newton) iterations after each run.
Row runTrials(int trials, int sites, const std::function<std::unique_ptr<cvt::Optimizer>()>& make,
  const std::function<void(const cvt::Optimizer&, Row&)>& counts)
{
  const cvt::PolygonDomain square({ { { -1, -1 }, { 1, -1 }, { 1, 1 }, { -1, 1 } } });
  Row row;
  for (int trial = 0; trial < trials; ++trial)
  {
    Eigen::VectorXd x =
      cvt::randomSites(square, cvt::Density(), sites, static_cast<std::uint64_t>(trial + 1));
    cvt::PlanarCVTObjective objective(square, cvt::Density(), sites);
    const std::unique_ptr<cvt::Optimizer> optimizer = make();
    const cvt::OptimizationResult result = optimizer->minimize(objective, x);
    row.Iterations += result.final().Iteration;
    row.Seconds += result.final().Seconds;
    counts(*optimizer, row);
    if (result.Reason == cvt::StopReason::Failure)
    {
      ++row.Failures;
      continue;
    }
    if (!result.converged())
    {
      ++row.Other;
    }
    switch (cvt::analyzeStability(objective, x).Kind)
    {
      case cvt::CriticalPointKind::Stable:
        ++row.Stable;
        break;
      case cvt::CriticalPointKind::Unstable:
        ++row.Unstable;
        break;
      case cvt::CriticalPointKind::Degenerate:
        ++row.Degenerate;
        break;
    }
  }
  row.LloydIterations /= trials;
  row.NewtonIterations /= trials;
  row.Iterations /= trials;
  row.Seconds /= trials;
  return row;
}
} // namespace

int main(int argc, char** argv)
{
  int trials = 100, sites = 100, threads = 1, maximumIterations = 20000;
  for (int a = 1; a < argc; ++a)
  {
    const std::string arg = argv[a];
    const bool hasValue = a + 1 < argc;
    if (arg == "--trials" && hasValue)
      trials = std::atoi(argv[++a]);
    else if (arg == "--sites" && hasValue)
      sites = std::atoi(argv[++a]);
    else if (arg == "--threads" && hasValue)
      threads = std::atoi(argv[++a]);
    else if (arg == "--max-iterations" && hasValue)
      maximumIterations = std::atoi(argv[++a]);
    else
    {
      std::fprintf(stderr,
        "usage: %s [--trials N] [--sites N] [--threads T] [--max-iterations N]\n", argv[0]);
      return 2;
    }
  }
  if (trials < 1 || sites < 2)
  {
    std::fprintf(stderr, "error: need --trials >= 1 and --sites >= 2\n");
    return 2;
  }
  tbb::global_control control(tbb::global_control::max_allowed_parallelism, std::max(threads, 1));
  const double tolerance = 0.5e-15;
  const double cpuStart = cpuSeconds();
  const auto wallStart = std::chrono::steady_clock::now();

  std::printf("Table IV: %d trials of %d uniform random sites in [-1,1]^2, |grad F| <= %.1e\n",
    trials, sites, tolerance);
  std::printf("%-16s %8s %8s %8s %8s %8s %10s %10s %9s   %s\n", "method", "failures", "unstable",
    "stable", "degen.", "other", "Lloyd it.", "Newton it.", "s/trial", "paper (fail unst stab Lloyd Newton)");
  const char* paper[] = { "96  4  0 124.25 28.25", "31 31 38 317.72 40.86", "3 17 80 388.59 25.41",
    "3  6 91 481.98 18.22", "2  4 94 622.11 11.72", "0  1 99 776.98  5.13" };
  try
  {
    using Measure = cvt::LloydNewtonOptimizer::SwitchMeasure;
    for (Measure measure : { Measure::HalfSquaredResidual, Measure::LargestSiteMove })
    {
    std::printf("Lloyd-Newton, epsilon compared with %s:\n",
      measure == Measure::LargestSiteMove ? "max_i |c_i - x_i|" : "1/2 sum_i |c_i - x_i|^2");
    int e = 0;
    for (double epsilon : { 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10 })
    {
      const Row row = runTrials(
        trials, sites,
        [&] {
          auto o = std::make_unique<cvt::LloydNewtonOptimizer>(epsilon);
          o->setSwitchMeasure(measure);
          o->setGradientTolerance(tolerance);
          o->setMaximumIterations(maximumIterations);
          return std::unique_ptr<cvt::Optimizer>(std::move(o));
        },
        [](const cvt::Optimizer& o, Row& r) {
          const auto& s = static_cast<const cvt::LloydNewtonOptimizer&>(o).statistics();
          r.LloydIterations += s.LloydIterations;
          r.NewtonIterations += s.NewtonIterations;
        });
      char label[32];
      std::snprintf(label, sizeof label, "LN eps=%.0e", epsilon);
      std::printf("%-16s %8d %8d %8d %8d %8d %10.2f %10.2f %9.4f   %s\n", label, row.Failures,
        row.Unstable, row.Stable, row.Degenerate, row.Other, row.LloydIterations,
        row.NewtonIterations, row.Seconds, paper[e++]);
    }
    }
    for (const auto& [label, method, period] : { std::tuple{ "L-BFGS(7)", cvt::Method::LBFGS, 0 },
           std::tuple{ "P-L-BFGS(7,20)", cvt::Method::PLBFGS, 20 } })
    {
      const Row row = runTrials(
        trials, sites,
        [&] {
          cvt::MethodParameters p;
          p.LBFGSMemory = 7;
          p.HessianUpdatePeriod = period > 0 ? period : p.HessianUpdatePeriod;
          p.GradientTolerance = tolerance;
          p.MaximumIterations = maximumIterations;
          return cvt::makeOptimizer(method, p);
        },
        [](const cvt::Optimizer&, Row&) {});
      std::printf("%-16s %8d %8d %8d %8d %8d %10s %10s %9.4f   %s (mean iterations %.2f)\n",
        label, row.Failures, row.Unstable, row.Stable, row.Degenerate, row.Other, "-", "-",
        row.Seconds, method == cvt::Method::LBFGS ? "0  0 100, 116.98 it." : "similar to L-BFGS",
        row.Iterations);
    }
  }
  catch (const cvt::Error& e)
  {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  std::printf("total: %.1f s wall, %.1f s CPU\n",
    std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count(),
    cpuSeconds() - cpuStart);
  return 0;
}
