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
#include <cstdint>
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

TEST(VolumeCVTOptimization, ASlidingSiteStaysWithinTheBoundarysReach)
{
  // The inward tilt of a slide may carry the site (at the trial step t) at
  // most half the on-boundary distance (1e-9 of the diagonal) off its
  // wall: a tilt of 1e-3 of the slide lifted pressed sites out of reach,
  // and their normal forces counted again in the measure every other
  // iteration (as in the plane, where it jumped between 4 and 0.01).
  const auto domain = unitCube();
  cvt::VolumeCVTObjective objective(domain, Density(), 1);
  const double reach = objective.onBoundaryDistance();
  EXPECT_NEAR(reach, 1e-9 * std::sqrt(3.0), 1e-24);
  Eigen::VectorXd x(3), d(3);
  for (const double gap : { 0.0, 0.25 * reach, 0.75 * reach })
  {
    for (const double t : { 1.0, 1e-3, 1e-6 })
    {
      x << gap, 0.5, 0.5;
      d << -1.0, 0.05, 0.0; // presses out through x = 0, slides along y
      ASSERT_EQ(objective.freezeBlockedSites(x, d, t), 1) << "gap " << gap << ", t = " << t;
      const double landing = x[0] + t * d[0];
      EXPECT_GE(d[0], 0.0) << "gap " << gap << ", t = " << t; // inward
      EXPECT_LT(landing, reach) << "gap " << gap << ", t = " << t;
      EXPECT_LE(landing, (gap + 0.5 * (reach - gap)) * (1.0 + 1e-12)) << "gap " << gap << ", t = " << t;
      EXPECT_EQ(d[1], 0.05);
      // Still on the wall there: only the slide's part of -g counts.
      Eigen::VectorXd moved = x + t * d, g(3);
      g << 1.0, -0.05, 0.0;
      EXPECT_NEAR(objective.stationarity(moved, g), 0.05, 1e-15) << "gap " << gap << ", t = " << t;
    }
  }
}

TEST(VolumeCVTOptimization, ASiteNearlyAtRestAlongItsWallNeverTurnsUphill)
{
  // Pressed hard into x = 0 with a tiny slide: the tilt against the wall
  // costs descent (d . n per unit) and stays below a tenth of the slide's
  // |s|^2, so the direction still descends along -g = d (with 1e-3 of the
  // slide it would ascend: 1e-8 - 1e-7).
  const auto domain = unitCube();
  cvt::VolumeCVTObjective objective(domain, Density(), 1);
  Eigen::VectorXd x(3), d(3);
  const Point3 given(-1.0, 1e-4, 0.0);
  for (const double t : { 1.0, 1e-3, 1e-6, 1e-9 })
  {
    x << 0.0, 0.5, 0.5;
    d = given;
    ASSERT_EQ(objective.freezeBlockedSites(x, d, t), 1);
    const double slide = 1e-4 * 1e-4;
    EXPECT_GE(given.dot(Point3(d)), 0.9 * slide * (1.0 - 1e-12)) << "t = " << t << ", d = " << d.transpose();
    EXPECT_GE(d[0], 0.0);
  }
}

TEST(VolumeCVTOptimization, ASlideStoppedByTheNextWallGoesHalfTheWay)
{
  // On x = 0 at height h, sliding down into the edge with the floor z = 0:
  // the floor stops the slide within 1% of the trial step
  // (BlockedStepFraction); the site goes half the way (it comes to rest in
  // the edge, where the cone of both walls decides) instead of waiting
  // short of it.
  const auto domain = unitCube();
  cvt::VolumeCVTObjective objective(domain, Density(), 1);
  Eigen::VectorXd x(3), d(3);
  for (const double t : { 1.0, 0.5 })
  {
    const double h = 0.004 * t;
    x << 0.0, 0.5, h;
    d << -0.1, 0.0, -1.0;
    ASSERT_EQ(objective.freezeBlockedSites(x, d, t), 1);
    EXPECT_NEAR(t * d[2], -0.5 * h, 1e-3 * h) << "t = " << t;
    EXPECT_EQ(d[1], 0.0);
    EXPECT_GE(d[0], 0.0);
    EXPECT_GE(objective.admissibleStep(x, d, t), 0.99 * t);
  }
  // In the edge itself the cone {u : u_x >= 0, u_z >= 0} leaves the slide
  // along it.
  x << 0.0, 0.5, 0.0;
  d << -0.1, 0.2, -1.0;
  ASSERT_EQ(objective.freezeBlockedSites(x, d, 1.0), 1);
  EXPECT_EQ(d[1], 0.2);
  EXPECT_GE(d[0], 0.0);
  EXPECT_GE(d[2], 0.0);
  EXPECT_LE(d[0] + d[2], objective.onBoundaryDistance());
}

TEST(VolumeCVTOptimization, TheFeasibleGradientLeavesOutTheWallsNormalForces)
{
  // L-BFGS builds its directions and correction pairs from
  // feasibleGradient(): g less, for a site on the boundary, the part of g_i
  // that only presses it out, so that those forces do not leak into the
  // other sites' directions. Its norm is the stationarity measure.
  const auto domain = notchedSlab();
  cvt::VolumeCVTObjective objective(domain, Density(), 2);
  Eigen::VectorXd x(6), g, feasible;
  x << -0.5, 0.2, 0.3, -0.8, -0.6, 0.7; // on the wall x = -0.5, and inside
  objective.evaluate(x, g);
  ASSERT_LT(g[0], 0.0); // -g presses site 0 out through x = -0.5 (normal +x)
  objective.feasibleGradient(x, g, feasible);
  EXPECT_NEAR(feasible[0], 0.0, 1e-15);
  EXPECT_EQ(feasible.segment<2>(1), g.segment<2>(1));
  EXPECT_EQ(feasible.tail<3>(), g.tail<3>());
  EXPECT_DOUBLE_EQ(objective.stationarity(x, g), feasible.norm());
  // A gradient pulling the site inward is feasible as it is.
  Eigen::VectorXd pulling = g;
  pulling[0] = -g[0];
  objective.feasibleGradient(x, pulling, feasible);
  EXPECT_EQ(feasible, pulling);
}

TEST(VolumeCVTOptimization, OnlySitesWithinABillionthOfTheDiagonalAreOnTheBoundary)
{
  // The measure may discount a normal force only where the site has come to
  // rest on the wall: 1e-9 of the diagonal (the error admitted in F is
  // |g_i| times it). 1e-7 off the wall, the site can still move out to it.
  const auto domain = notchedSlab();
  cvt::VolumeCVTObjective objective(domain, Density(), 1);
  const double diagonal = (domain.upperCorner() - domain.lowerCorner()).norm();
  EXPECT_NEAR(objective.onBoundaryDistance(), 1e-9 * diagonal, 1e-24);
  Eigen::VectorXd x(3), g(3);
  g << -1.0, 0.0, 0.5; // -g points out through x = -0.5 (outward normal +x)
  for (const double gap : { 1e-7 * diagonal, 2e-9 * diagonal })
  {
    x << -0.5 - gap, 0.2, 0.3;
    EXPECT_DOUBLE_EQ(objective.stationarity(x, g), g.norm()) << "gap " << gap;
  }
  x << -0.5 - 0.5e-9 * diagonal, 0.2, 0.3;
  EXPECT_NEAR(objective.stationarity(x, g), 0.5, 1e-15);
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
    // On the wall: within the on-boundary distance (1e-9 of the diagonal,
    // 3e-9), inside. A sliding site's inward tilt keeps it within half the
    // reach it has left at each step, so it may end anywhere in it.
    EXPECT_LE(x[0], -0.5) << method->name();
    EXPECT_GT(x[0], -0.5 - objective.onBoundaryDistance()) << method->name();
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

namespace
{
// The slab [0,1] x [0,3]^2 and 27 cubes of side 0.5 beyond it, half a side
// apart (Kuhn tetrahedra of a 6^3 grid on [0,3]^3): with 20 sites many
// cells span several islands, their centroids lie in the gaps, and their
// sites end pressed against the islands' walls.
PolyhedronDomain islandsOffASlab()
{
  const TetrahedralMesh mesh = subBoxTetrahedra(Point3(0, 0, 0), Point3(3, 3, 3), 6,
    [](const Point3& c)
    {
      const int i = static_cast<int>(c.x() / 0.5), j = static_cast<int>(c.y() / 0.5),
                k = static_cast<int>(c.z() / 0.5);
      return i < 2 || (i % 2 == 0 && j % 2 == 0 && k % 2 == 0);
    });
  return PolyhedronDomain::fromTetrahedra(mesh.Points, mesh.Tetrahedra);
}
} // namespace

TEST(VolumeCVTOptimization, LBFGSConvergesWithSitesPressedAgainstIslandWalls)
{
  // The walls' normal forces on the pressed sites, which no step can
  // relieve, must not enter the other sites' quasi-Newton directions
  // (feasibleGradient, as in the plane): with them (the default g, same
  // KKT measure), L-BFGS reset its memory 29 times and took 712 iterations
  // (3351 evaluations) for seed 0 and did not converge in 1000 for seed 1;
  // with the feasible gradient 354 and 208 iterations.
  const auto domain = islandsOffASlab();
  for (const std::uint64_t seed : { 0u, 1u })
  {
    const int n = 20;
    Eigen::VectorXd x = cvt::randomSitesInVolume(domain, Density(), n, seed);
    cvt::VolumeCVTObjective objective(domain, Density(), n);
    cvt::LBFGSOptimizer lbfgs(7);
    lbfgs.setMaximumIterations(500);
    lbfgs.setGradientTolerance(1e-7);
    const auto result = lbfgs.minimize(objective, x);
    EXPECT_EQ(result.Reason, cvt::StopReason::GradientTolerance) << "seed " << seed << ": " << result.Message;
    // A constrained minimum: some sites are held on walls, grad F is not 0.
    Eigen::VectorXd g;
    objective.evaluate(x, g);
    EXPECT_GT(g.norm(), 0.1) << "seed " << seed;
    EXPECT_LT(objective.stationarity(x, g), 1e-7) << "seed " << seed;
  }
}
