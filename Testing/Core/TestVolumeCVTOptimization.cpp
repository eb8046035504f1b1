// The 3D CVT energy under the optimizers: Lloyd decreases F monotonically,
// L-BFGS keeps the exact k^3 grid CVT, and the BCC oracle (DESIGN.md): for
// n = 4000 sites in a cube, the converged G_eff = F n^{2/3} / (3 A^{5/3})
// lies within 3% of 0.0785433 (truncated octahedra; the boundary layer of a
// finite domain sits slightly above). In a non-convex domain a site whose
// centroid lies beyond a wall converges onto the wall (the constrained CVT),
// where only the part of -grad F the walls admit counts (KKT), and blocked
// sites slide along walls.
#include "Common/Random.h"
#include "Objective/VolumeCVTObjective.h"
#include "Optimization/LBFGSOptimizer.h"
#include "Optimization/LloydOptimizer.h"
#include "Sampling/RandomSitesInVolume.h"

#include "VolumeTestShapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>


// Non-convex surfaces are tetrahedralised by TetGen, optional at build time.
#define CVT_REQUIRE_TETGEN()                                                                      \
  if (!cvt::PolyhedronDomain::canTetrahedralize())                                               \
  GTEST_SKIP() << "built without TetGen (libtet1.5-dev): non-convex surfaces are rejected"

using cvt::Density;
using cvt::Point3;
using cvt::PolyhedronDomain;
using namespace cvt::testing;

namespace
{

PolyhedronDomain unitCube()
{
  const Surface s = boxSurface(Point3(0, 0, 0), Point3(1, 1, 1));
  return PolyhedronDomain::fromSurface(s.Points, s.Triangles);
}

// The slab [-1,1]^2 x [0,1] without the notch [-0.5,1] x [-0.5,0.5] x [0,1]
// (Kuhn tetrahedra): a "C" of volume 2.5 whose centroid (-0.15, 0, 0.5)
// lies in the notch, outside. With one site F(x) = F(c) + m |x - c|^2, so
// the constrained CVT is the domain point nearest to c: (-0.5, 0, 0.5), on
// the notch's inner wall, where grad F = 2 m (x - c) points out.
PolyhedronDomain notchedSlab()
{
  const TetrahedralMesh mesh = subBoxTetrahedra(Point3(-1, -1, 0), Point3(1, 1, 1), 4,
    [](const Point3& c) { return !(c.x() > -0.5 && std::abs(c.y()) < 0.5); });
  return PolyhedronDomain::fromTetrahedra(mesh.Points, mesh.Tetrahedra);
}

// The projection of v onto {u : u . n_k <= 0} by Dykstra's alternating
// projections onto the half-spaces (an oracle independent of the face
// enumeration in tangentialPart).
Point3 coneProjectionByDykstra(const Point3& v, const std::vector<Point3>& normals)
{
  Point3 u = v;
  std::vector<Point3> corrections(normals.size(), Point3::Zero());
  for (int sweep = 0; sweep < 20000; ++sweep)
  {
    for (std::size_t k = 0; k < normals.size(); ++k)
    {
      const Point3 y = u + corrections[k];
      const double excess = y.dot(normals[k]);
      const Point3 projected = excess > 0.0 ? Point3(y - excess * normals[k]) : y;
      corrections[k] = y - projected;
      u = projected;
    }
  }
  return u;
}

} // namespace

TEST(VolumeCVTOptimization, LloydDecreasesEnergy)
{
  CVT_REQUIRE_TETGEN();
  const Surface l = lShapedPrism();
  const auto domain = PolyhedronDomain::fromSurface(l.Points, l.Triangles);
  cvt::VolumeCVTObjective objective(domain, Density(), 100);
  Eigen::VectorXd x = cvt::randomSitesInVolume(domain, Density(), 100, 3);
  cvt::LloydOptimizer lloyd;
  lloyd.setMaximumIterations(20);
  const auto result = lloyd.minimize(objective, x);
  ASSERT_GE(result.History.size(), 10u);
  for (std::size_t k = 1; k < result.History.size(); ++k)
  {
    EXPECT_LE(result.History[k].Energy, result.History[k - 1].Energy * (1.0 + 1e-14));
  }
  EXPECT_LT(result.final().Energy, 0.8 * result.History.front().Energy);
}

TEST(VolumeCVTOptimization, SitesPressedAgainstTheBoundarySlideAlongIt)
{
  // Active set (as in the plane): a site on the boundary whose search
  // direction points out would cap every site's step at 0, and L-BFGS would
  // stop; it slides along the wall instead (the direction's tangential
  // part, tilted slightly inward), or waits when nothing of it is
  // tangential; the others keep their directions.
  const auto domain = unitCube();
  cvt::VolumeCVTObjective objective(domain, Density(), 3);
  Eigen::VectorXd x(9), d(9);
  x << 0.0, 0.5, 0.5, 0.5, 0.5, 0.5, 1.0 - 1e-12, 0.25, 0.75;
  d << -0.1, 0.05, 0.0, 0.2, -0.1, 0.1, 0.3, 0.0, 0.0;
  const Eigen::VectorXd given = d;
  EXPECT_EQ(objective.admissibleStep(x, d, 1.0), 0.0);
  EXPECT_EQ(objective.freezeBlockedSites(x, d, 1.0), 2);
  // Site 0 on x = 0: its slide (0, 0.05, 0), tilted inward by at most
  // 1e-3 of its length.
  EXPECT_GT(d[0], 0.0);
  EXPECT_LE(d[0], 1e-3 * 0.05);
  EXPECT_EQ(d[1], 0.05);
  EXPECT_EQ(d[2], 0.0);
  EXPECT_EQ(d.segment<3>(3), given.segment<3>(3));
  EXPECT_TRUE(d.segment<3>(6).isZero()); // pushed straight out of x = 1
  EXPECT_GT(objective.admissibleStep(x, d, 1.0), 0.99);
  // Moving along the face or inward is not blocked.
  d << 0.0, 0.1, 0.1, 0.2, -0.1, 0.1, -0.3, 0.0, 0.0;
  EXPECT_EQ(objective.freezeBlockedSites(x, d, 1.0), 0);
}

TEST(VolumeCVTOptimization, TangentialPartIsTheProjectionOntoTheWallsCone)
{
  // Random cones of one to four walls (as at a face, an edge, a corner of
  // a fine surface) and random vectors, against Dykstra's projections.
  cvt::RandomGenerator random(5);
  const auto unit = [&]()
  {
    Point3 p;
    do
    {
      p = Point3(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1));
    } while (p.norm() < 0.1 || p.norm() > 1.0);
    return Point3(p.normalized());
  };
  for (int trial = 0; trial < 200; ++trial)
  {
    // Walls whose cone has an interior: normals within 80 degrees of -a.
    const Point3 a = unit();
    std::vector<Point3> normals;
    const int count = 1 + trial % 4;
    while (static_cast<int>(normals.size()) < count)
    {
      const Point3 n = unit();
      if (n.dot(-a) > std::cos(80.0 * M_PI / 180.0))
      {
        normals.push_back(n);
      }
    }
    const Point3 v = 2.0 * unit();
    const Point3 p = cvt::VolumeCVTObjective::tangentialPart(v, normals);
    EXPECT_LT((p - coneProjectionByDykstra(v, normals)).norm(), 1e-9) << "trial " << trial;
  }
}

TEST(VolumeCVTOptimization, StationarityDiscountsOnlyWhatTheWallsForbid)
{
  const auto domain = notchedSlab();
  cvt::VolumeCVTObjective objective(domain, Density(), 1);
  Eigen::VectorXd g;
  Eigen::VectorXd x(3);
  x << -0.7, 0.2, 0.3; // inside: all of g counts
  objective.evaluate(x, g);
  EXPECT_DOUBLE_EQ(objective.stationarity(x, g), g.norm());
  x << -0.5, 0.2, 0.3; // on the wall x = -0.5 (outward normal +x): g_y, g_z count
  objective.evaluate(x, g);
  EXPECT_GT(-g[0], 0.0); // descent points out, into the notch
  EXPECT_NEAR(objective.stationarity(x, g), g.tail<2>().norm(), 1e-12);
  x << -0.5, 0.5, 0.5; // the notch's edge at y = 0.5: descent leaves through both walls
  objective.evaluate(x, g);
  EXPECT_NEAR(objective.stationarity(x, g), 0.0, 1e-12);
}

TEST(VolumeCVTOptimization, ASiteWhoseCentroidIsOutsideConvergesOnTheWall)
{
  const auto domain = notchedSlab();
  cvt::LBFGSOptimizer lbfgs(7);
  cvt::LloydOptimizer lloyd;
  for (cvt::Optimizer* method : { static_cast<cvt::Optimizer*>(&lbfgs), static_cast<cvt::Optimizer*>(&lloyd) })
  {
    // From the upper arm the site meets the wall x = -0.5 away from the
    // optimum and must slide along it.
    cvt::VolumeCVTObjective objective(domain, Density(), 1);
    Eigen::VectorXd x(3);
    x << -0.8, 0.7, 0.2;
    method->setMaximumIterations(200);
    method->setGradientTolerance(1e-10);
    const auto result = method->minimize(objective, x);
    EXPECT_TRUE(result.converged()) << method->name() << ": " << result.Message;
    EXPECT_NEAR(x[0], -0.5, 1e-9) << method->name();
    EXPECT_NEAR(x[1], 0.0, 1e-7) << method->name();
    EXPECT_NEAR(x[2], 0.5, 1e-7) << method->name();
    // The full gradient stays 2 m |x - c| = 2 * 2.5 * 0.35.
    Eigen::VectorXd g;
    objective.evaluate(x, g);
    EXPECT_NEAR(g.norm(), 1.75, 1e-6);
    EXPECT_LT(objective.stationarity(x, g), 1e-9);
  }
}

TEST(VolumeCVTOptimization, GridStaysAnExactCVT)
{
  const auto domain = unitCube();
  const int k = 4;
  Eigen::VectorXd x(3 * k * k * k);
  for (int i = 0; i < k * k * k; ++i)
  {
    x.segment<3>(3 * i) = (Point3(i % k, (i / k) % k, i / (k * k)) + Point3::Constant(0.5)) / k;
  }
  const Eigen::VectorXd start = x;
  cvt::VolumeCVTObjective objective(domain, Density(), k * k * k);
  cvt::LBFGSOptimizer lbfgs(7);
  const auto result = lbfgs.minimize(objective, x);
  EXPECT_TRUE(result.converged());
  EXPECT_LT((x - start).norm(), 1e-12);
  EXPECT_NEAR(result.final().Energy, 1.0 / (4.0 * k * k), 1e-15);
}

TEST(VolumeCVTOptimization, BCCOracle)
{
  const auto domain = unitCube();
  const int n = 4000;
  cvt::VolumeCVTObjective objective(domain, Density(), n);
  Eigen::VectorXd x = cvt::randomSitesInVolume(domain, Density(), n, 2009);
  cvt::LBFGSOptimizer lbfgs(7);
  lbfgs.setMaximumIterations(400);
  lbfgs.setGradientTolerance(1e-7);
  const auto result = lbfgs.minimize(objective, x);
  const double f = result.final().Energy;
  const double g = f * std::pow(n, 2.0 / 3.0) / 3.0; // A = 1
  std::printf("BCC oracle: %d iterations, %lld evaluations, %.2f s, F = %.8g, |grad F| = %.3g, "
              "G_eff = %.6f (BCC 0.0785433), stop: %s\n",
    result.final().Iteration, result.final().Evaluations, result.final().Seconds, f,
    result.final().GradientNorm, g, cvt::toString(result.Reason));
  EXPECT_NEAR(g, 0.0785433, 0.03 * 0.0785433);
  EXPECT_LT(result.final().GradientNorm, 1e-4);
}
