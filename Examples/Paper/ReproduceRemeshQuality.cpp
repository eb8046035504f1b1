// Remesh quality figures of issue 5 (the ACVD comparison): remesh a triangle
// surface to N vertices with the constrained CVT (L-BFGS(7), at most 100
// iterations or |grad F| reduced 1000x, corners of angle defect >= 45
// degrees fixed, feature lines of 45 degrees (or the angle given; 0: none)
// kept, as in Testing/Core/TestSurfaceRemesher.cpp) and print
//  - closed / manifold, boundary loops of the input and of the remesh,
//  - valence-6 share of the interior vertices, smallest angle, share of
//    triangles whose smallest angle is under 30 degrees,
//  - two-sided Hausdorff distance to the input (sampled, 8 steps per
//    triangle edge, both ways) in % of the bounding-box diagonal,
//  - wall and CPU seconds of the remesh (CPU: all threads of the process).
// ACVD on the npm bunny at 5,000 vertices (issue 5): 58.7% valence 6,
// smallest angle 27.8 degrees, 0.01% under 30 degrees, Hausdorff 0.55%, 0.84 s.
//
//   cvt_remesh_quality <mesh.off> [vertices = 5000] [threads = 2] [iterations = 100]
//                      [feature angle in degrees = 45]
#include "Common/OffFile.h"

#include "Density/Density.h"
#include "Remesh/MeshQuality.h"
#include "Remesh/SurfaceRemesher.h"

#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <string>

int main(int argc, char** argv)
{
  if (argc < 2)
  {
    std::fprintf(stderr,
      "usage: %s <mesh.off> [vertices = 5000] [threads = 2] [iterations = 100] [feature angle = 45]\n",
      argv[0]);
    return 2;
  }
  try
  {
    const long long vertices = argc > 2 ? std::atoll(argv[2]) : 5000;
    const int threads = argc > 3 ? std::atoi(argv[3]) : 2;
    const int iterations = argc > 4 ? std::atoi(argv[4]) : 100;
    const double featureAngle = argc > 5 ? std::atof(argv[5]) : 45.0;
    tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, threads);
    const cvt::examples::OffMesh mesh = cvt::examples::readOffFile(argv[1]);
    const cvt::SurfaceDomain input = cvt::SurfaceDomain::fromTriangles(mesh.Points, mesh.Triangles);
    std::printf("%s: %ld vertices, %ld triangles, %zu boundary loops; remesh to %lld vertices, "
                "%d threads, at most %d L-BFGS(7) iterations\n",
      argv[1], static_cast<long>(input.numberOfVertices()), static_cast<long>(input.numberOfTriangles()),
      input.boundaryLoops().size(), vertices, threads, iterations);

    cvt::SurfaceRemeshParameters parameters;
    parameters.NumberOfSites = vertices;
    parameters.MaximumIterations = iterations;
    parameters.CornerDefect = M_PI / 4;
    parameters.FeatureAngle = featureAngle * M_PI / 180.0;
    const std::clock_t cpu0 = std::clock();
    const auto wall0 = std::chrono::steady_clock::now();
    const cvt::SurfaceRemeshResult result = cvt::remeshSurface(input, cvt::Density(), parameters);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;

    std::vector<cvt::Point3> points(static_cast<std::size_t>(result.Sites.size()));
    for (Eigen::Index i = 0; i < result.Sites.size(); ++i)
    {
      points[i] = result.Sites.Positions.segment<3>(3 * i);
    }
    const cvt::MeshQuality q = cvt::measureMeshQuality(points, result.Triangles);
    const cvt::SurfaceDomain remesh = cvt::SurfaceDomain::fromTriangles(points, result.Triangles);
    const double hausdorff = cvt::hausdorffDistance(input, remesh, 8) / input.diagonal();
    const cvt::IterationRecord& last = result.Optimization.final();

    std::printf("optimization: %d iterations, %lld evaluations, |grad F| reduced %.0fx (%s)\n",
      last.Iteration, last.Evaluations,
      result.Optimization.History.front().GradientNorm / last.GradientNorm, result.Optimization.Message.c_str());
    std::printf("remesh: %lld vertices, %lld triangles, %s, %s, boundary loops %lld (input %zu), "
                "isolated sites %lld, boundary sites added %lld\n",
      q.Vertices, q.Triangles, result.Mesh.isManifold() ? "manifold" : "NOT manifold",
      result.Mesh.isClosedManifold() ? "closed" : "not closed", result.Mesh.BoundaryLoops,
      input.boundaryLoops().size(), result.Mesh.IsolatedSites, result.BoundarySitesAdded);
    std::printf("restricted Delaunay triangulation: %s\n", result.Mesh.describe().c_str());
    std::printf("feature lines (%.0f degrees): %lld lines of %lld edges, %lld fixed sites\n", featureAngle,
      result.FeatureLines, result.FeatureEdges, result.FixedSites);
    std::printf("valence 6: %.1f%% of %lld interior vertices\n", 100.0 * q.InteriorValence6, q.InteriorVertices);
    std::printf("smallest angle: %.1f degrees (mean of the smallest angles %.1f)\n", q.MinimumAngle,
      q.MeanMinimumAngle);
    std::printf("smallest angle under 30 degrees: %.3f%% of the triangles\n", 100.0 * q.FractionBelow30);
    std::printf("two-sided Hausdorff distance: %.3f%% of the bounding-box diagonal\n", 100.0 * hausdorff);
    std::printf("time: %.3f s wall, %.3f s CPU\n", wall, cpu);
    return 0;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
