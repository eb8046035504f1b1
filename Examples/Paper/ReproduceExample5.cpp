// Reproduces Example 5 of Liu et al. 2009, §5.1 (3D CVT, rho = 1): 2000
// random sites in a convex polyhedron with the bounding box
// [-3.236, 3.236] x [-2.427, 2.427] x [-1.942, 1.942], every method from the
// same initial sites, and prints Table III-style rows beside the paper's.
//
// The paper does not say which polyhedron it used. Here: the regular
// icosahedron with vertices (0, +-1, +-phi), (+-1, +-phi, 0), (+-phi, 0, +-1)
// (phi the golden ratio, so each coordinate reaches +-phi = +-1.618), scaled
// by (2, 1.5, 1.2): its bounding box is exactly (2 phi, 1.5 phi, 1.2 phi) =
// (3.236, 2.427, 1.942), the paper's. Convex, so cells are clipped by its
// 20 face planes. Volume 5/12 (3 + sqrt 5) 2^3 * 3.6 = 62.83.
//
// F depends on the polyhedron's volume V (F ~ V^{5/3} / n^{2/3}), and the
// paper's is not this one, so the rows also give the dimensionless
// G_eff = F n^{2/3} / (3 V^{5/3}) (BCC optimum 0.0785433): the paper's F and
// G_eff agree for V = 58.9 if its G_eff is like ours.
//
// Runs single-threaded by default, like the paper's timings. Seconds are
// wall time (the optimizer's clock) and CPU time of the run (the machine
// may be shared: CPU time is the figure to compare).
//
//   cvt_paper_example5 [--sites N] [--seed S] [--threads T] [--all]
//                      [--delaunay] [--history DIR]   (writes DIR/example5_<method>.csv)
// --all adds the paper's other rows (Newton, P-L-BFGS(20,10), P-L-BFGS(200,20)).
// --delaunay evaluates energy and gradient through the triangulation too
// (by default they clip cells by nearest neighbours: RestrictedVoronoi3D.h).
#include "Common/Errors.h"
#include "Common/FileLabel.h"
#include "Common/ProcessTime.h"
#include "Density/Density.h"
#include "Domain/PolyhedronDomain.h"
#include "Objective/VolumeCVTObjective.h"
#include "Optimization/OptimizerFactory.h"
#include "Sampling/RandomSitesInVolume.h"

#include <tbb/global_control.h>

#include <Eigen/Geometry>

#include <cctype>
#include <cmath>
#include <cstdio>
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
  const char* Paper; // the paper's Table III row, for comparison
};

std::vector<Row> rows(bool all)
{
  using cvt::Method;
  // Table III: iterations, function calls, seconds, F, |grad F|.
  std::vector<Row> result = { { "Lloyd", Method::Lloyd, 0, 0, "1000  1000 197.53  1.3530904  2.144e-4" },
    { "L-BFGS(7)", Method::LBFGS, 7, 0, "487   498 100.17  1.3513974  8.850e-8" },
    { "L-BFGS(20)", Method::LBFGS, 20, 0, "645   665 136.25  1.3511813  9.971e-8" },
    { "P-L-BFGS(20,20)", Method::PLBFGS, 20, 20, "313   428  94.33  1.3517604  9.865e-8" } };
  if (all)
  {
    result.push_back({ "Newton", Method::Newton, 0, 0, "236   493 202.39  1.3519816  9.864e-8" });
    result.push_back(
      { "P-L-BFGS(20,10)", Method::PLBFGS, 20, 10, "266   439 102.00  1.3519459  6.684e-8" });
    result.push_back(
      { "P-L-BFGS(200,20)", Method::PLBFGS, 200, 20, "299   400  91.36  1.3519590  7.620e-8" });
  }
  return result;
}

// The icosahedron described above: 12 vertices, and as faces the 20 triples
// of vertices at mutual distance 2 (the edge length), oriented outward.
cvt::PolyhedronDomain scaledIcosahedron()
{
  const double phi = 0.5 * (1.0 + std::sqrt(5.0));
  std::vector<cvt::Point3> v;
  for (double a : { -1.0, 1.0 })
  {
    for (double b : { -phi, phi })
    {
      v.emplace_back(0.0, a, b);
      v.emplace_back(a, b, 0.0);
      v.emplace_back(b, 0.0, a);
    }
  }
  const auto isEdge = [&](int i, int j) { return std::abs((v[i] - v[j]).norm() - 2.0) < 1e-9; };
  std::vector<cvt::Triangle> faces;
  for (int i = 0; i < 12; ++i)
  {
    for (int j = i + 1; j < 12; ++j)
    {
      for (int k = j + 1; k < 12; ++k)
      {
        if (isEdge(i, j) && isEdge(j, k) && isEdge(i, k))
        {
          const bool outward = (v[j] - v[i]).cross(v[k] - v[i]).dot(v[i] + v[j] + v[k]) > 0.0;
          faces.push_back(outward ? cvt::Triangle{ i, j, k } : cvt::Triangle{ i, k, j });
        }
      }
    }
  }
  if (faces.size() != 20)
  {
    throw cvt::InvalidDomainError("icosahedron construction found " + std::to_string(faces.size()) + " faces");
  }
  const Eigen::Vector3d scale(2.0, 1.5, 1.2);
  for (cvt::Point3& p : v)
  {
    p = p.cwiseProduct(scale);
  }
  return cvt::PolyhedronDomain::fromSurface(v, faces);
}

} // namespace

int main(int argc, char** argv)
{
  std::string historyDir;
  long long sites = 2000;
  std::uint64_t seed = 1;
  int threads = 1;
  bool all = false, delaunay = false;
  for (int a = 1; a < argc; ++a)
  {
    const std::string arg = argv[a];
    const bool hasValue = a + 1 < argc;
    if (arg == "--sites" && hasValue)
      sites = std::atoll(argv[++a]);
    else if (arg == "--seed" && hasValue)
      seed = std::strtoull(argv[++a], nullptr, 10);
    else if (arg == "--threads" && hasValue)
      threads = std::atoi(argv[++a]);
    else if (arg == "--history" && hasValue)
      historyDir = argv[++a];
    else if (arg == "--all")
      all = true;
    else if (arg == "--delaunay")
      delaunay = true;
    else
    {
      std::fprintf(stderr,
        "usage: %s [--sites N] [--seed S] [--threads T] [--all] [--delaunay] [--history DIR]\n", argv[0]);
      return 2;
    }
  }
  tbb::global_control control(tbb::global_control::max_allowed_parallelism, std::max(threads, 1));
  try
  {
    const cvt::PolyhedronDomain domain = scaledIcosahedron();
    const cvt::Density rho;
    const Eigen::VectorXd start = cvt::randomSitesInVolume(domain, rho, sites, seed);
    const cvt::Point3 &lo = domain.lowerCorner(), &hi = domain.upperCorner();
    std::printf("Example 5: %lld sites, seed %llu, %d thread(s); icosahedron scaled by (2, 1.5, 1.2),"
                " bbox [%.3f, %.3f] x [%.3f, %.3f] x [%.3f, %.3f], volume %.4f\n",
      sites, static_cast<unsigned long long>(seed), std::max(threads, 1), lo.x(), hi.x(), lo.y(),
      hi.y(), lo.z(), hi.z(), domain.volume());
    std::printf("(paper rows: iterations, calls, seconds, F, |grad F|)\n");
    std::printf("%-17s %6s %6s %9s %9s %13s %11s %9s %9s   %s\n", "method", "iter", "calls",
      "seconds", "cpu s", "F_final", "|grad F|", "G_eff", "cpu/iter", "paper");
    const double gScale =
      std::pow(static_cast<double>(sites), 2.0 / 3.0) / (3.0 * std::pow(domain.volume(), 5.0 / 3.0));
    for (const Row& row : rows(all))
    {
      cvt::MethodParameters parameters;
      parameters.LBFGSMemory = row.Memory > 0 ? row.Memory : parameters.LBFGSMemory;
      parameters.HessianUpdatePeriod = row.Period > 0 ? row.Period : parameters.HessianUpdatePeriod;
      const std::unique_ptr<cvt::Optimizer> optimizer = cvt::makeOptimizer(row.Method, parameters);
      cvt::VolumeCVTObjective objective(domain, rho, sites);
      objective.diagram().setNeighborClipping(!delaunay);
      Eigen::VectorXd x = start;
      const double cpuStart = cpuSeconds();
      const cvt::OptimizationResult result = optimizer->minimize(objective, x);
      const double cpu = cpuSeconds() - cpuStart;
      const cvt::IterationRecord& last = result.final();
      std::printf("%-17s %6d %6lld %9.2f %9.2f %13.7f %11.3e %9.6f %9.4f   %s\n",
        row.Label.c_str(), last.Iteration, last.Evaluations, last.Seconds, cpu, last.Energy,
        last.GradientNorm, gScale * last.Energy, last.Iteration > 0 ? cpu / last.Iteration : 0.0,
        row.Paper);
      const cvt::RestrictedVoronoi3D::Statistics delaunay = objective.diagram().statistics();
      std::printf("%-17s evaluations by neighbour clipping: %lld; Delaunay updates: %lld built, "
        "%lld kept, %lld repaired\n", "", delaunay.NeighborClipped, delaunay.Builds, delaunay.Kept,
        delaunay.Repairs);
      std::fflush(stdout);
      if (!result.converged())
      {
        std::printf("%-17s stopped: %s\n", "", result.Message.c_str());
      }
      if (!historyDir.empty())
      {
        std::ofstream csv(historyDir + "/example5_" + fileLabel(row.Label) + ".csv");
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
  catch (const cvt::Error& e)
  {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
