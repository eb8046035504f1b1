// Times the 3D CVT in a non-convex volume given as a closed surface (OFF),
// phase by phase, the way `cvt volume` runs it:
//   domain  - PolyhedronDomain::fromSurface (checks, self-intersection
//             test, TetGen tetrahedralisation);
//   lbfgs   - an L-BFGS(7) run of K iterations from random sites (seed 0),
//             per evaluation (includes the step control and the optimizer);
//   eval    - one energy + gradient evaluation at the final sites (the
//             triangulation kept);
//   hessian - the same with the exact Hessian;
//   pieces  - the output polyhedra (RestrictedVoronoi3D::cellPieces);
//   closest - PolyhedronDomain::closestPoint of n points outside the
//             domain (the Lloyd map of a centroid that left it), per point.
// Usage: cvt_benchmark_nonconvexvolume MESH.off [--sites N] [--iterations K]
//        [--threads T] [--repeat R] [--case C]...
// (--case runs only the named phases after the domain, e.g. under callgrind;
// lbfgs is needed for the final sites of eval/hessian/pieces, which
// otherwise use the random sites). Prints wall and process-CPU milliseconds
// (CPU summed over threads: meaningful when other jobs share the cores),
// and per phase the figures that must not change when only speed does: the
// energy to all digits, the sum of masses, the number of pieces.
#include "Common/OffFile.h"
#include "Common/ProcessTime.h"
#include "Domain/PolyhedronDomain.h"
#include "Objective/VolumeCVTObjective.h"
#include "Optimization/LBFGSOptimizer.h"
#include "Sampling/RandomSitesInVolume.h"
#include "Voronoi/RestrictedVoronoi3D.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

namespace
{

using Clock = cvt::examples::WallClock;
using cvt::examples::cpuMilliseconds;
using cvt::examples::median;
constexpr auto milliseconds = cvt::examples::wallMilliseconds;

// Times `run` R times; prints the medians and the check figures it returns.
template <typename Run>
void phase(const char* name, int repeat, Run&& run)
{
  std::vector<double> wall, cpu;
  std::string check;
  for (int r = 0; r < repeat; ++r)
  {
    const double c0 = cpuMilliseconds();
    const auto t0 = Clock::now();
    check = run();
    wall.push_back(milliseconds(t0, Clock::now()));
    cpu.push_back(cpuMilliseconds() - c0);
  }
  std::printf("| %-8s | %11.2f | %11.2f | %s |\n", name, median(wall), median(cpu), check.c_str());
  std::fflush(stdout);
}

std::string format(const char* f, double a, double b = 0.0, double c = 0.0)
{
  char text[256];
  std::snprintf(text, sizeof text, f, a, b, c);
  return text;
}

} // namespace

int main(int argc, char** argv)
{
  std::string mesh;
  long sites = 300;
  int iterations = 10, threads = 1, repeat = 3;
  std::vector<std::string> cases;
  for (int a = 1; a < argc; ++a)
  {
    const auto next = [&]() { return a + 1 < argc ? argv[++a] : ""; };
    if (!std::strcmp(argv[a], "--sites"))
    {
      sites = std::atol(next());
    }
    else if (!std::strcmp(argv[a], "--iterations"))
    {
      iterations = std::atoi(next());
    }
    else if (!std::strcmp(argv[a], "--threads"))
    {
      threads = std::atoi(next());
    }
    else if (!std::strcmp(argv[a], "--repeat"))
    {
      repeat = std::atoi(next());
    }
    else if (!std::strcmp(argv[a], "--case"))
    {
      cases.emplace_back(next());
    }
    else if (argv[a][0] != '-' && mesh.empty())
    {
      mesh = argv[a];
    }
    else
    {
      mesh.clear();
      break;
    }
  }
  if (mesh.empty() || sites < 1 || iterations < 0 || threads < 1 || repeat < 1)
  {
    std::fprintf(stderr,
      "usage: %s MESH.off [--sites N] [--iterations K] [--threads T] [--repeat R] "
      "[--case lbfgs|eval|hessian|pieces|closest]...\n",
      argv[0]);
    return 2;
  }
  const auto wanted = [&](const char* name)
  { return cases.empty() || std::find(cases.begin(), cases.end(), name) != cases.end(); };
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);

  const cvt::examples::OffMesh off = cvt::examples::readOffFile(mesh);
  std::printf("%s: %zu triangles, %ld sites, %d iterations, %d thread(s)\n\n", mesh.c_str(),
    off.Triangles.size(), sites, iterations, threads);
  std::printf("| phase    | wall ms     | cpu ms      | check |\n");
  std::printf("|----------|-------------|-------------|-------|\n");
  const double c0 = cpuMilliseconds();
  const auto t0 = Clock::now();
  const cvt::PolyhedronDomain domain = cvt::PolyhedronDomain::fromSurface(off.Points, off.Triangles);
  std::printf("| domain   | %11.2f | %11.2f | %zu tetrahedra, volume %.17g |\n",
    milliseconds(t0, Clock::now()), cpuMilliseconds() - c0, domain.tetrahedra().size(),
    domain.volume());

  Eigen::VectorXd x = cvt::randomSitesInVolume(domain, cvt::Density(), sites, 0);
  cvt::VolumeCVTObjective objective(domain, cvt::Density(), sites);
  Eigen::VectorXd g;
  if (wanted("lbfgs") && iterations > 0)
  {
    long long evaluations = 0;
    phase("lbfgs", 1,
      [&]()
      {
        cvt::LBFGSOptimizer lbfgs(7);
        lbfgs.setMaximumIterations(iterations);
        const auto result = lbfgs.minimize(objective, x);
        evaluations = result.final().Evaluations;
        return format("%.0f evaluations, F = %.17g, |grad F| = %.6g",
          static_cast<double>(evaluations), result.final().Energy, result.final().GradientNorm);
      });
  }
  const auto checkOf = [&]()
  {
    return format("F = %.17g, sum m = %.17g", objective.diagram().energy(),
      objective.diagram().masses().sum());
  };
  if (wanted("eval"))
  {
    phase("eval", repeat, [&]() { objective.evaluate(x, g); return checkOf(); });
  }
  if (wanted("hessian"))
  {
    Eigen::SparseMatrix<double> h;
    phase("hessian", repeat,
      [&]()
      {
        objective.evaluate(x, g, &h);
        return checkOf() + format(", sum |H| = %.17g", h.cwiseAbs().sum());
      });
  }
  if (wanted("pieces"))
  {
    objective.evaluate(x, g);
    phase("pieces", repeat,
      [&]()
      {
        const auto pieces = objective.diagram().cellPieces();
        double mass = 0.0, moment = 0.0;
        std::size_t faces = 0;
        for (const auto& p : pieces)
        {
          mass += p.Mass;
          faces += p.Faces.size();
          for (const cvt::Point3& v : p.Vertices)
          {
            moment += v.sum();
          }
        }
        return format("%.0f pieces, %.0f faces, sum m = %.17g", static_cast<double>(pieces.size()),
                 static_cast<double>(faces), mass) +
          format(", sum of vertex coordinates %.17g", moment);
      });
  }
  if (wanted("closest"))
  {
    // Points beyond the boundary: each site pushed out from the domain's
    // centre of box by half the box diagonal.
    const cvt::Point3 centre = 0.5 * (domain.lowerCorner() + domain.upperCorner());
    const double reach = 0.5 * (domain.upperCorner() - domain.lowerCorner()).norm();
    std::vector<cvt::Point3> points;
    for (long i = 0; i < sites; ++i)
    {
      const cvt::Point3 p = x.segment<3>(3 * i);
      points.push_back(p + reach * (p - centre).normalized());
    }
    phase("closest", repeat,
      [&]()
      {
        double sum = 0.0;
        for (const cvt::Point3& p : points)
        {
          sum += (domain.closestPoint(p) - p).norm();
        }
        return format("sum of distances %.17g (%.0f points)", sum, static_cast<double>(points.size()));
      });
  }
  return 0;
}
