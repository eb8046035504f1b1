// Times one energy + gradient evaluation of the 3D CVT in the unit cube
// (rho = 1, uniform random sites) in the situations an optimizer meets,
// with RestrictedVoronoi3D's own choice between nearest-neighbour clipping
// and the triangulation (the default: the "path" column says "auto"; the
// statistics say which evaluations took the triangulation) or, with
// --delaunay, always through the kept, repaired or rebuilt triangulation:
//   scratch  - a new diagram: Delaunay construction + all cells;
//   same     - the same sites again: the triangulation is kept (check only);
//   moved    - every site moved by 1e-3 of the mean spacing (near
//              convergence: the check passes or a few vertices are repaired);
//   lbfgs    - the mean cost per evaluation over an L-BFGS(7) run of 50
//              iterations from the random sites (includes the optimizer);
//   threshold - (only when asked for) the Delaunay update alone after
//              moving every site by a random offset of a given fraction
//              of the spacing: rebuilt against repaired (however many sites
//              the check blames), best CPU time of R, with the blamed count:
//              where repairing stops paying sets the repair limit.
// Usage: cvt_benchmark_volumecvt [sites...] [--threads T] [--repeat R] [--case C] [--delaunay]
// (--case runs only case C, e.g. under callgrind; may be repeated).
// Prints a table: sites, threads, case, wall and CPU milliseconds per
// evaluation (medians over R repetitions; CPU time is the process's, summed
// over threads, which stays meaningful when other jobs share the cores),
// and the Delaunay update counts.
#include "Delaunay/Delaunay3D.h"
#include "Domain/PolyhedronDomain.h"
#include "Objective/VolumeCVTObjective.h"
#include "Optimization/LBFGSOptimizer.h"
#include "Sampling/RandomSitesInVolume.h"
#include "Voronoi/RestrictedVoronoi3D.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <random>
#include <string>
#include <vector>

namespace
{

using Clock = std::chrono::steady_clock;

double milliseconds(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// Process CPU time in milliseconds.
double cpuMilliseconds()
{
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

cvt::PolyhedronDomain unitCube()
{
  std::vector<cvt::Point3> p;
  for (int k = 0; k < 8; ++k)
  {
    p.emplace_back(k & 1, (k >> 1) & 1, (k >> 2) & 1);
  }
  const std::vector<cvt::Triangle> t = { { 0, 2, 3 }, { 0, 3, 1 }, { 4, 5, 7 }, { 4, 7, 6 },
    { 0, 1, 5 }, { 0, 5, 4 }, { 2, 6, 7 }, { 2, 7, 3 }, { 0, 4, 6 }, { 0, 6, 2 }, { 1, 3, 7 },
    { 1, 7, 5 } };
  return cvt::PolyhedronDomain::fromSurface(p, t);
}

// The last column is the energy of the case's last evaluation, to all
// digits: a change that should not alter results can be checked by it.
bool delaunayPath = false; // --delaunay

void row(long n, int threads, const char* what, double ms, double cpu,
  const cvt::RestrictedVoronoi3D::Statistics& s, double energy)
{
  std::printf("| %7ld | %7d | %-8s | %-8s | %10.3f | %10.3f | %6lld | %6lld | %7lld | %.17g |\n", n,
    threads, delaunayPath ? "delaunay" : "auto", what, ms, cpu, s.Builds, s.Kept, s.Repairs,
    energy);
}

} // namespace

int main(int argc, char** argv)
{
  std::vector<long> sizes;
  int threads = 1, repeat = 11;
  std::vector<std::string> cases;
  for (int a = 1; a < argc; ++a)
  {
    if (!std::strcmp(argv[a], "--threads") && a + 1 < argc)
    {
      threads = std::atoi(argv[++a]);
    }
    else if (!std::strcmp(argv[a], "--repeat") && a + 1 < argc)
    {
      repeat = std::atoi(argv[++a]);
    }
    else if (!std::strcmp(argv[a], "--case") && a + 1 < argc)
    {
      cases.emplace_back(argv[++a]);
    }
    else if (!std::strcmp(argv[a], "--delaunay"))
    {
      delaunayPath = true;
    }
    else if (std::atol(argv[a]) > 0)
    {
      sizes.push_back(std::atol(argv[a]));
    }
    else
    {
      std::fprintf(stderr, "usage: %s [SITES ...] [--threads T] [--repeat R] [--case scratch|same|moved|lbfgs|threshold] [--delaunay]\n", argv[0]);
      return 2;
    }
  }
  if (sizes.empty())
  {
    sizes = { 2000, 100000 };
  }
  const auto asked = [&](const char* name)
  { return std::find(cases.begin(), cases.end(), name) != cases.end(); };
  const auto wanted = [&](const char* name) { return cases.empty() || asked(name); };
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const cvt::PolyhedronDomain cube = unitCube();

  std::printf("| sites   | threads | path     | case     | wall ms    | cpu ms     | builds | kept   | repairs | energy |\n");
  std::printf("|---------|---------|----------|----------|------------|------------|--------|--------|---------|--------|\n");
  for (long n : sizes)
  {
    const Eigen::VectorXd x = cvt::randomSitesInVolume(cube, cvt::Density(), n, 1);
    const int r = n > 20000 ? std::max(3, repeat / 3) : repeat;
    Eigen::VectorXd g;

    std::vector<double> times, cpu;
    cvt::RestrictedVoronoi3D::Statistics stats;
    double energy = 0.0;
    for (int k = 0; k < r && wanted("scratch"); ++k)
    {
      cvt::RestrictedVoronoi3D rvd(cube, cvt::Density());
      rvd.setNeighborClipping(!delaunayPath);
      const double c0 = cpuMilliseconds();
      const auto t0 = Clock::now();
      rvd.compute(x);
      rvd.gradient(g);
      times.push_back(milliseconds(t0, Clock::now()));
      cpu.push_back(cpuMilliseconds() - c0);
      stats = rvd.statistics();
      energy = rvd.energy();
    }
    if (wanted("scratch"))
    {
      row(n, threads, "scratch", median(times), median(cpu), stats, energy);
    }

    cvt::RestrictedVoronoi3D rvd(cube, cvt::Density());
    rvd.setNeighborClipping(!delaunayPath);
    rvd.compute(x);
    times.clear();
    cpu.clear();
    for (int k = 0; k < r && wanted("same"); ++k)
    {
      const double c0 = cpuMilliseconds();
      const auto t0 = Clock::now();
      rvd.compute(x);
      rvd.gradient(g);
      times.push_back(milliseconds(t0, Clock::now()));
      cpu.push_back(cpuMilliseconds() - c0);
    }
    if (wanted("same"))
    {
      row(n, threads, "same", median(times), median(cpu), rvd.statistics(), rvd.energy());
    }

    // Moves towards the centroids by a small fraction (stays inside).
    times.clear();
    cpu.clear();
    Eigen::VectorXd y = x;
    for (int k = 0; k < r && wanted("moved"); ++k)
    {
      const Eigen::VectorXd c = rvd.centroids();
      y += 1e-3 * (c - y);
      const double c0 = cpuMilliseconds();
      const auto t0 = Clock::now();
      rvd.compute(y);
      rvd.gradient(g);
      times.push_back(milliseconds(t0, Clock::now()));
      cpu.push_back(cpuMilliseconds() - c0);
    }
    if (wanted("moved"))
    {
      row(n, threads, "moved", median(times), median(cpu), rvd.statistics(), rvd.energy());
    }

    if (n <= 20000 && wanted("lbfgs"))
    {
      cvt::VolumeCVTObjective objective(cube, cvt::Density(), n);
      objective.diagram().setNeighborClipping(!delaunayPath);
      cvt::LBFGSOptimizer lbfgs(7);
      lbfgs.setMaximumIterations(50);
      Eigen::VectorXd z = x;
      const double c0 = cpuMilliseconds();
      const auto t0 = Clock::now();
      const auto result = lbfgs.minimize(objective, z);
      const double total = milliseconds(t0, Clock::now()), totalCpu = cpuMilliseconds() - c0;
      const double evaluations = static_cast<double>(result.final().Evaluations);
      row(n, threads, "lbfgs", total / evaluations, totalCpu / evaluations,
        objective.diagram().statistics(), result.final().Energy);
    }

    if (asked("threshold"))
    {
      // From the random sites and from sites after 200 L-BFGS(7) iterations
      // (well spaced, as where repairs happen).
      cvt::VolumeCVTObjective objective(cube, cvt::Density(), n);
      cvt::LBFGSOptimizer lbfgs(7);
      lbfgs.setMaximumIterations(200);
      Eigen::VectorXd optimized = x;
      lbfgs.minimize(objective, optimized);
      std::printf("\n| sites | start | offset / spacing | blamed | blamed %% | moves | rebuild cpu ms | repair cpu ms | repair result |\n");
      std::printf("|---|---|---|---|---|---|---|---|---|\n");
      const double spacing = std::cbrt(1.0 / static_cast<double>(n));
      for (int start = 0; start < 2; ++start)
      for (double offset : { 0.0002, 0.0005, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05 })
      {
        const Eigen::VectorXd& from = start == 0 ? x : optimized;
        std::mt19937_64 random(7);
        std::uniform_real_distribution<double> unit(-1.0, 1.0);
        Eigen::VectorXd moved = from;
        for (Eigen::Index k = 0; k < moved.size(); ++k)
        {
          moved[k] += offset * spacing * unit(random);
        }
        double rebuild = 1e300, repair = 1e300;
        long long blamed = 0, moves = 0;
        const char* result = "";
        for (int k = 0; k < r; ++k)
        {
          cvt::Delaunay3D a;
          a.update(from);
          a.reset();
          double c0 = cpuMilliseconds();
          a.update(moved);
          rebuild = std::min(rebuild, cpuMilliseconds() - c0);
          cvt::Delaunay3D b;
          b.setRepairLimit(static_cast<std::size_t>(n));
          b.update(from);
          c0 = cpuMilliseconds();
          const cvt::Delaunay3D::Update u = b.update(moved);
          repair = std::min(repair, cpuMilliseconds() - c0);
          blamed = b.statistics().Blamed;
          moves = b.statistics().Moves;
          result = u == cvt::Delaunay3D::Update::Repaired ? "repaired"
            : u == cvt::Delaunay3D::Update::Kept          ? "kept"
                                                          : "rebuilt (repair gave up)";
        }
        std::printf("| %ld | %s | %.4f | %lld | %.1f | %lld | %.3f | %.3f | %s |\n", n,
          start == 0 ? "random" : "L-BFGS 200 it.", offset, blamed,
          100.0 * static_cast<double>(blamed) / static_cast<double>(n), moves, rebuild, repair,
          result);
      }
    }
  }
  return 0;
}
