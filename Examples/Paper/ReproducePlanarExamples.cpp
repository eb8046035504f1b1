// Reproduces the planar experiments of Liu et al. 2009, §5.1: Example 3
// (regular octagon, rho = 1) and Example 4 (regular hexagon, rho =
// exp(-20(x^2+y^2)) + 0.05 sin^2(pi x) sin^2(pi y)), 2000 random sites, every
// method from the same initial sites, and prints Table I/II-style rows beside
// the paper's. Runs single-threaded by default, like the paper's timings.
//
// Example 4's text gives the hexagon's bounding box as [-2,2] x [-1.732,1.732]
// (vertices at (+-2, 0)); with that hexagon every method ends ~5% above the
// paper's F. Turned by 30 degrees (bounding box [-1.732,1.732] x [-2,2]) the
// energies agree with the paper's to ~1%, so "4r" runs that variant too.
//
// Seconds are wall time (the optimizer's clock) and CPU time of the run.
//
//   cvt_paper_planar [--example 3|4|4r|all] [--sites N] [--seed S] [--threads T]
//                    [--history DIR]   (writes DIR/exampleE_<method>.csv)
//                    [--method LABEL]  (only that row, e.g. "P-L-BFGS(20,20)"; repeatable)
//                    [--repeat R]      (each row R times, the fastest CPU time shown)
#include "Common/Errors.h"
#include "Common/FileLabel.h"
#include "Common/ProcessTime.h"
#include "Density/Density.h"
#include "Domain/PolygonDomain.h"
#include "Objective/PlanarCVTObjective.h"
#include "Optimization/OptimizerFactory.h"
#include "Sampling/RandomSites.h"

#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <cstring>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

using cvt::examples::cpuSeconds;
using cvt::examples::fileLabel;

namespace
{
struct Row
{
  std::string Label;
  cvt::Method Method;
  int Memory;
  int Period;
  const char* Paper; // the paper's row, for comparison
};

struct Example
{
  std::string Name;
  cvt::PolygonDomain Domain;
  cvt::Density Rho;
  std::vector<Row> Rows;
};

cvt::PolygonLoop regularPolygon(int k, double radius, double phase = 0.0)
{
  cvt::PolygonLoop loop;
  for (int i = 0; i < k; ++i)
  {
    const double t = phase + 2.0 * M_PI * i / k;
    loop.emplace_back(radius * std::cos(t), radius * std::sin(t));
  }
  return loop;
}

double exampleFourDensity(const Eigen::Vector3d& p)
{
  const double s = std::sin(M_PI * p.x()) * std::sin(M_PI * p.y());
  return std::exp(-20.0 * (p.x() * p.x() + p.y() * p.y())) + 0.05 * s * s;
}

std::vector<Row> rows(bool four)
{
  using cvt::Method;
  // The paper's Table I (Example 3) and Table II (Example 4):
  // iterations, function calls, seconds, F, |grad F|.
  if (!four)
  {
    return { { "L-BFGS(7)", Method::LBFGS, 7, 0, "304   320   6.14  1.0369816e-2  9.462e-8" },
      { "L-BFGS(20)", Method::LBFGS, 20, 0, "451   490   9.75  1.0363602e-2  8.405e-8" },
      { "Lloyd", Method::Lloyd, 0, 0, "1000  1000 17.75  1.0379564e-2  9.756e-6" },
      { "Newton", Method::Newton, 0, 0, "144   263  15.44  1.0377779e-2  9.705e-8" },
      { "P-L-BFGS(20,10)", Method::PLBFGS, 20, 10, "182   239   6.17  1.0366966e-2  8.408e-8" },
      { "P-L-BFGS(20,20)", Method::PLBFGS, 20, 20, "203   264   6.14  1.0366771e-2  8.916e-8" },
      { "P-L-BFGS(200,20)", Method::PLBFGS, 200, 20, "228   280   8.43  1.0372586e-2  7.586e-8" } };
  }
  return { { "L-BFGS(7)", Method::LBFGS, 7, 0, "332   338  30.39  1.4287259e-4  4.406e-8" },
    { "L-BFGS(20)", Method::LBFGS, 20, 0, "270   272  24.58  1.4314150e-4  4.406e-8" },
    { "Lloyd", Method::Lloyd, 0, 0, "1000  1000 88.72  1.4401771e-4  4.778e-7" },
    { "Newton", Method::Newton, 0, 0, "177   304 105.52  1.4192786e-4  3.491e-8" },
    { "P-L-BFGS(20,10)", Method::PLBFGS, 20, 10, "140   168  21.47  1.4173879e-4  3.489e-8" },
    { "P-L-BFGS(20,20)", Method::PLBFGS, 20, 20, "154   221  23.37  1.4175610e-4  4.254e-8" },
    { "P-L-BFGS(200,20)", Method::PLBFGS, 200, 20, "172   229  26.06  1.4162808e-4  4.223e-8" } };
}

void run(const Example& example, long long sites, std::uint64_t seed, const std::string& historyDir,
  const std::vector<std::string>& only, int repeat)
{
  const Eigen::VectorXd start = cvt::randomSites(example.Domain, example.Rho, sites, seed);
  std::printf("\nExample %s: %lld sites, seed %llu (paper rows: iterations, calls, seconds, F, |grad F|)\n",
    example.Name.c_str(), sites, static_cast<unsigned long long>(seed));
  std::printf("%-17s %6s %6s %9s %9s %15s %11s %9s   %s\n", "method", "iter", "calls", "seconds",
    "cpu s", "F_final", "|grad F|", "s/iter", "paper");
  for (const Row& row : example.Rows)
  {
    if (!only.empty() && std::find(only.begin(), only.end(), row.Label) == only.end())
    {
      continue;
    }
    cvt::MethodParameters parameters;
    parameters.LBFGSMemory = row.Memory > 0 ? row.Memory : parameters.LBFGSMemory;
    parameters.HessianUpdatePeriod = row.Period > 0 ? row.Period : parameters.HessianUpdatePeriod;
    std::unique_ptr<cvt::Optimizer> optimizer;
    try
    {
      optimizer = cvt::makeOptimizer(row.Method, parameters);
    }
    catch (const cvt::Error& e)
    {
      std::printf("%-17s (not available: %s)\n", row.Label.c_str(), e.what());
      continue;
    }
    // The fastest of `repeat` identical runs (deterministic: same result),
    // each in a fresh objective: later runs find the heap warm.
    cvt::OptimizationResult result;
    double cpu = 0.0, wall = 0.0;
    for (int r = 0; r < std::max(repeat, 1); ++r)
    {
      cvt::PlanarCVTObjective objective(example.Domain, example.Rho, sites);
      Eigen::VectorXd x = start;
      const double cpuStart = cpuSeconds();
      cvt::OptimizationResult run = optimizer->minimize(objective, x);
      const double runCpu = cpuSeconds() - cpuStart;
      if (r == 0 || runCpu < cpu)
      {
        cpu = runCpu;
        wall = run.final().Seconds;
      }
      result = std::move(run);
    }
    cvt::IterationRecord last = result.final();
    last.Seconds = wall;
    std::printf("%-17s %6d %6lld %9.3f %9.3f %15.8e %11.3e %9.5f   %s\n", row.Label.c_str(),
      last.Iteration, last.Evaluations, last.Seconds, cpu, last.Energy, last.GradientNorm,
      last.Iteration > 0 ? last.Seconds / last.Iteration : 0.0, row.Paper);
    if (!result.converged())
    {
      std::printf("%-17s stopped: %s\n", "", result.Message.c_str());
    }
    if (!historyDir.empty())
    {
      std::ofstream csv(historyDir + "/example" + example.Name + "_" + fileLabel(row.Label) + ".csv");
      csv << "iteration,energy,gradient_norm,evaluations,seconds\n";
      csv.precision(17);
      for (const cvt::IterationRecord& r : result.History)
      {
        csv << r.Iteration << ',' << r.Energy << ',' << r.GradientNorm << ',' << r.Evaluations
            << ',' << r.Seconds << '\n';
      }
    }
  }
}
} // namespace

int main(int argc, char** argv)
{
  std::string which = "all", historyDir;
  std::vector<std::string> only;
  long long sites = 2000;
  std::uint64_t seed = 1;
  int threads = 1;
  int repeat = 1;
  for (int a = 1; a < argc; ++a)
  {
    const std::string arg = argv[a];
    const bool hasValue = a + 1 < argc;
    if (arg == "--example" && hasValue)
      which = argv[++a];
    else if (arg == "--sites" && hasValue)
      sites = std::atoll(argv[++a]);
    else if (arg == "--seed" && hasValue)
      seed = std::strtoull(argv[++a], nullptr, 10);
    else if (arg == "--threads" && hasValue)
      threads = std::atoi(argv[++a]);
    else if (arg == "--history" && hasValue)
      historyDir = argv[++a];
    else if (arg == "--method" && hasValue)
      only.emplace_back(argv[++a]);
    else if (arg == "--repeat" && hasValue)
      repeat = std::atoi(argv[++a]);
    else
    {
      std::fprintf(stderr,
        "usage: %s [--example 3|4|4r|all] [--sites N] [--seed S] [--threads T] [--history DIR] [--method LABEL] [--repeat R]\n",
        argv[0]);
      return 2;
    }
  }
  tbb::global_control control(tbb::global_control::max_allowed_parallelism, std::max(threads, 1));
  try
  {
    if (which == "3" || which == "all")
    {
      run({ "3", cvt::PolygonDomain({ regularPolygon(8, 2.0) }), cvt::Density(), rows(false) },
        sites, seed, historyDir, only, repeat);
    }
    const cvt::Density rho = cvt::Density::function(exampleFourDensity, 1);
    if (which == "4" || which == "all")
    {
      // Regular hexagon with vertices at radius 2: bounding box [-2,2] x [-1.732,1.732].
      run({ "4", cvt::PolygonDomain({ regularPolygon(6, 2.0) }), rho, rows(true) }, sites, seed,
        historyDir, only, repeat);
    }
    if (which == "4r" || which == "all")
    {
      // The same hexagon turned by 30 degrees: bounding box [-1.732,1.732] x [-2,2].
      run({ "4r", cvt::PolygonDomain({ regularPolygon(6, 2.0, M_PI / 6) }), rho, rows(true) },
        sites, seed, historyDir, only, repeat);
    }
  }
  catch (const cvt::Error& e)
  {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
