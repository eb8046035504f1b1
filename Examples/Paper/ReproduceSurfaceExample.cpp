// Paper §6.3 analogue: constrained CVT on a real closed mesh of the Lion's
// scale (25,002 vertices, 50,000 faces in the paper), initial sites = the
// mesh vertices, Lloyd's method (1000 iterations) against L-BFGS(7): how
// many iterations and seconds L-BFGS needs to reach the energy Lloyd has
// after 1000 iterations (paper, Lion: 44 vs 1000 iterations, 216 s vs
// 6112 s; Rocker: 36 vs 1000, 34.5 s vs 1268 s).
//
//   cvt_paper_surface <mesh.off> [Lloyd iterations = 1000] [threads = 2]
//
// The mesh used for BENCHMARKS.md is armadillo.off (26,002 vertices, 52,000
// faces, closed, genus 0) from Debian's libcgal-demo:
//   apt-get download libcgal-demo && dpkg -x libcgal-demo_*.deb x &&
//   tar xzf x/usr/share/doc/libcgal-demo/data.tar.gz   # -> data/meshes/
// The plain CCVT of the paper: no fixed corner sites.
#include "Common/OffFile.h"
#include "Common/ProcessTime.h"

#include "Density/Density.h"
#include "Objective/SurfaceCVTObjective.h"
#include "Optimization/LBFGSOptimizer.h"
#include "Optimization/LloydOptimizer.h"
#include "Sampling/SurfaceSites.h"

#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <string>

using cvt::examples::cpuSeconds;

int main(int argc, char** argv)
{
  if (argc < 2)
  {
    std::fprintf(stderr, "usage: %s <mesh.off> [Lloyd iterations = 1000] [threads = 2]\n", argv[0]);
    return 2;
  }
  try
  {
    const int lloydIterations = argc > 2 ? std::atoi(argv[2]) : 1000;
    const int threads = argc > 3 ? std::atoi(argv[3]) : 2;
    tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, threads);
    const cvt::examples::OffMesh mesh = cvt::examples::readOffFile(argv[1]);
    const cvt::SurfaceDomain domain = cvt::SurfaceDomain::fromTriangles(mesh.Points, mesh.Triangles);
    const cvt::SurfaceSites start = cvt::vertexSurfaceSites(domain);
    std::printf("%s: %ld vertices, %ld triangles, %zu boundary loops, area %.6g, bbox %.3g x %.3g x %.3g; "
                "%ld sites (the vertices), %d threads\n",
      argv[1], static_cast<long>(domain.numberOfVertices()), static_cast<long>(domain.numberOfTriangles()),
      domain.boundaryLoops().size(), domain.area(), domain.upperCorner().x() - domain.lowerCorner().x(),
      domain.upperCorner().y() - domain.lowerCorner().y(), domain.upperCorner().z() - domain.lowerCorner().z(),
      static_cast<long>(start.size()), threads);

    // Lloyd, the budget of the paper.
    cvt::SurfaceCVTObjective lloydObjective(domain, cvt::Density(), start.Constraints);
    cvt::LloydOptimizer lloyd;
    lloyd.setMaximumIterations(lloydIterations);
    lloyd.setGradientTolerance(0.0);
    Eigen::VectorXd xl = start.Positions;
    double cpu0 = cpuSeconds();
    const cvt::OptimizationResult rl = lloyd.minimize(lloydObjective, xl);
    const double lloydCpu = cpuSeconds() - cpu0;
    const cvt::IterationRecord& endLloyd = rl.final();

    // L-BFGS(7) from the same sites until it reaches Lloyd's energy.
    cvt::SurfaceCVTObjective lbfgsObjective(domain, cvt::Density(), start.Constraints);
    cvt::LBFGSOptimizer lbfgs(7);
    lbfgs.setMaximumIterations(lloydIterations);
    lbfgs.setGradientTolerance(0.0);
    const double target = endLloyd.Energy;
    lbfgs.setIterationCallback([target](const cvt::IterationRecord& row) { return row.Energy > target; });
    Eigen::VectorXd xb = start.Positions;
    cpu0 = cpuSeconds();
    const cvt::OptimizationResult rb = lbfgs.minimize(lbfgsObjective, xb);
    const double lbfgsCpu = cpuSeconds() - cpu0;
    const cvt::IterationRecord& endLbfgs = rb.final();

    std::printf("\n%-10s %10s %12s %12s %12s %16s %14s\n", "method", "iterations", "evaluations",
      "seconds", "CPU seconds", "F", "|grad F|");
    std::printf("%-10s %10d %12lld %12.2f %12.2f %16.9e %14.4e\n", "start", 0, 1LL,
      rl.History.front().Seconds, 0.0, rl.History.front().Energy, rl.History.front().GradientNorm);
    std::printf("%-10s %10d %12lld %12.2f %12.2f %16.9e %14.4e\n", "Lloyd", endLloyd.Iteration,
      endLloyd.Evaluations, endLloyd.Seconds, lloydCpu, endLloyd.Energy, endLloyd.GradientNorm);
    std::printf("%-10s %10d %12lld %12.2f %12.2f %16.9e %14.4e\n", "L-BFGS(7)", endLbfgs.Iteration,
      endLbfgs.Evaluations, endLbfgs.Seconds, lbfgsCpu, endLbfgs.Energy, endLbfgs.GradientNorm);
    std::printf("\nL-BFGS(7) %s Lloyd's energy after %d iterations in %d iterations (%.1fx fewer), "
                "%.2f s vs %.2f s (%.1fx faster)\n",
      endLbfgs.Energy <= target ? "reached" : "did NOT reach", endLloyd.Iteration, endLbfgs.Iteration,
      static_cast<double>(endLloyd.Iteration) / std::max(1, endLbfgs.Iteration), endLbfgs.Seconds,
      endLloyd.Seconds, endLloyd.Seconds / std::max(1e-9, endLbfgs.Seconds));
    // Convergence curves for plotting: iteration, F, |grad F|, seconds.
    if (const char* csv = std::getenv("CVT_HISTORY_CSV"))
    {
      if (FILE* f = std::fopen(csv, "w"))
      {
        std::fprintf(f, "method,iteration,energy,gradient_norm,seconds\n");
        for (const auto& [name, result] : { std::make_pair("Lloyd", &rl), std::make_pair("LBFGS7", &rb) })
        {
          for (const cvt::IterationRecord& row : result->History)
          {
            std::fprintf(f, "%s,%d,%.12e,%.6e,%.4f\n", name, row.Iteration, row.Energy, row.GradientNorm, row.Seconds);
          }
        }
        std::fclose(f);
      }
    }
    return endLbfgs.Energy <= target ? 0 : 1;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
