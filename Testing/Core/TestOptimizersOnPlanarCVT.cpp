// The optimizers on the real planar CVT energy: L-BFGS reaches the paper's
// Table IV tolerance |grad F| <= 0.5e-15, where F changes only at rounding
// level; in a non-convex domain the step control keeps every site inside;
// Lloyd decreases F.
#include "PlanarDomains.h"

#include "Density/Density.h"
#include "Objective/PlanarCVTObjective.h"
#include "Optimization/LBFGSOptimizer.h"
#include "Optimization/LloydOptimizer.h"
#include "Sampling/RandomSites.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace
{

using cvt::StopReason;

TEST(OptimizersOnPlanarCVT, LBFGSReachesTableFourToleranceBelowRoundingOfF)
{
  // Paper Table IV: 100 random sites in [-1, 1]^2, stop at |grad F| <=
  // 0.5e-15. F ~ 2.6e-2 then changes by ~1e-30 per step, far below its
  // rounding (~3e-18): the line search must progress on the slopes.
  const cvt::PolygonDomain square({ cvt::testing::rectangleLoop(-1, -1, 1, 1) });
  const cvt::Density rho;
  for (std::uint64_t trial = 1; trial <= 5; ++trial)
  {
    Eigen::VectorXd x = cvt::randomSites(square, rho, 100, 1000 + trial);
    cvt::PlanarCVTObjective objective(square, rho, 100);
    cvt::LBFGSOptimizer optimizer(7);
    optimizer.setGradientTolerance(0.5e-15);
    optimizer.setMaximumIterations(1000);
    const cvt::OptimizationResult result = optimizer.minimize(objective, x);
    SCOPED_TRACE("trial " + std::to_string(trial));
    EXPECT_EQ(result.Reason, StopReason::GradientTolerance) << result.Message;
    EXPECT_LE(result.final().GradientNorm, 0.5e-15);
    // The state belongs to x: the gradient 2 m (x - c) recomputed from the
    // objective's masses and centroids is the final one.
    Eigen::VectorXd g(x.size());
    for (Eigen::Index i = 0; i < 100; ++i)
    {
      g.segment<2>(2 * i) =
        2.0 * objective.masses()[i] * (x.segment<2>(2 * i) - objective.centroids().segment<2>(2 * i));
    }
    EXPECT_NEAR(g.norm(), result.final().GradientNorm, 1e-16);
    // F never rises by more than its rounding level.
    for (std::size_t i = 1; i < result.History.size(); ++i)
    {
      EXPECT_LE(result.History[i].Energy, result.History[i - 1].Energy * (1.0 + 1e-12));
    }
  }
}

TEST(OptimizersOnPlanarCVT, LBFGSKeepsSitesInsideANonConvexDomain)
{
  const cvt::PolygonDomain comb = cvt::testing::comb();
  const cvt::Density rho;
  Eigen::VectorXd x = cvt::randomSites(comb, rho, 80, 7);
  cvt::PlanarCVTObjective objective(comb, rho, 80);
  cvt::LBFGSOptimizer optimizer(7);
  optimizer.setGradientTolerance(1e-9);
  const cvt::OptimizationResult result = optimizer.minimize(objective, x);
  EXPECT_EQ(result.Reason, StopReason::GradientTolerance) << result.Message;
  EXPECT_LT(result.final().Energy, result.History.front().Energy);
  for (Eigen::Index i = 0; i < 80; ++i)
  {
    EXPECT_TRUE(comb.contains(cvt::Point2(x[2 * i], x[2 * i + 1]))) << "site " << i;
  }
}

TEST(OptimizersOnPlanarCVT, LloydDecreasesTheEnergy)
{
  const cvt::PolygonDomain octagon = cvt::testing::exampleThreeOctagon();
  const cvt::Density rho;
  Eigen::VectorXd x = cvt::randomSites(octagon, rho, 300, 3);
  cvt::PlanarCVTObjective objective(octagon, rho, 300);
  cvt::LloydOptimizer optimizer;
  optimizer.setMaximumIterations(100);
  const cvt::OptimizationResult result = optimizer.minimize(objective, x);
  EXPECT_EQ(result.Reason, StopReason::MaximumIterations);
  for (std::size_t i = 1; i < result.History.size(); ++i)
  {
    EXPECT_LE(result.History[i].Energy,
      result.History[i - 1].Energy * (1.0 + 4.0 * std::numeric_limits<double>::epsilon()));
  }
  EXPECT_LT(result.final().GradientNorm, 0.1 * result.History.front().GradientNorm);
}

} // namespace
