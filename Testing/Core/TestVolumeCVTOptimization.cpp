// The 3D CVT energy under the optimizers: Lloyd decreases F monotonically,
// L-BFGS keeps the exact k^3 grid CVT, and the BCC oracle (DESIGN.md): for
// n = 4000 sites in a cube, the converged G_eff = F n^{2/3} / (3 A^{5/3})
// lies within 3% of 0.0785433 (truncated octahedra; the boundary layer of a
// finite domain sits slightly above).
#include "Objective/VolumeCVTObjective.h"
#include "Optimization/LBFGSOptimizer.h"
#include "Optimization/LloydOptimizer.h"
#include "Sampling/RandomSitesInVolume.h"

#include "VolumeTestShapes.h"

#include <gtest/gtest.h>

#include <cmath>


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

TEST(VolumeCVTOptimization, SitesPressedAgainstTheBoundarySitTheStepOut)
{
  // Active set (as in the plane): a site on the boundary whose search
  // direction points out would cap every site's step at 0, and L-BFGS would
  // stop; it is frozen instead, the others keep their directions.
  const auto domain = unitCube();
  cvt::VolumeCVTObjective objective(domain, Density(), 3);
  Eigen::VectorXd x(9), d(9);
  x << 0.0, 0.5, 0.5, 0.5, 0.5, 0.5, 1.0 - 1e-12, 0.25, 0.75;
  d << -0.1, 0.05, 0.0, 0.2, -0.1, 0.1, 0.3, 0.0, 0.0;
  const Eigen::VectorXd given = d;
  EXPECT_EQ(objective.admissibleStep(x, d, 1.0), 0.0);
  EXPECT_EQ(objective.freezeBlockedSites(x, d, 1.0), 2);
  EXPECT_TRUE(d.segment<3>(0).isZero());
  EXPECT_EQ(d.segment<3>(3), given.segment<3>(3));
  EXPECT_TRUE(d.segment<3>(6).isZero());
  EXPECT_GT(objective.admissibleStep(x, d, 1.0), 0.99);
  // Moving along the face or inward is not blocked.
  d << 0.0, 0.1, 0.1, 0.2, -0.1, 0.1, -0.3, 0.0, 0.0;
  EXPECT_EQ(objective.freezeBlockedSites(x, d, 1.0), 0);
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
