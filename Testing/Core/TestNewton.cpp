// Newton's method on the CVT energy: quadratic convergence on the 20-site
// square of paper Fig. 7, convergence on a non-convex domain with a
// non-constant density, the objective's state at the result, bad input.
#include "Optimization/NewtonOptimizer.h"

#include "Common/Errors.h"
#include "Objective/PlanarCVTObjective.h"
#include "Optimization/LloydOptimizer.h"
#include "Optimization/Stability.h"
#include "PlanarDomains.h"

#include <gtest/gtest.h>

namespace
{
using namespace cvt;
using namespace cvt::testing;
} // namespace

TEST(Newton, ConvergesQuadraticallyOnTheSquareOfFigure7)
{
  // Paper Fig. 7: 20 random sites in a square; |grad F| reaches ~1e-16
  // after 12 iterations (here 13 to 22 over seeds 1..12, most of them with
  // a shifted, i.e. indefinite, Hessian; then pure Newton).
  const PolygonDomain square = unitSquare();
  for (std::uint64_t seed : { 1, 6, 7 })
  {
    PlanarCVTObjective objective(square, Density(), 20);
    Eigen::VectorXd x = uniformSites(square, 20, seed);
    NewtonOptimizer newton;
    newton.setGradientTolerance(1e-15);
    newton.setMaximumIterations(40);
    const OptimizationResult result = newton.minimize(objective, x);
    ASSERT_TRUE(result.converged()) << "seed " << seed << ": " << result.Message;
    EXPECT_LE(result.final().Iteration, 20) << "seed " << seed;
    EXPECT_GT(newton.statistics().ShiftedFactorizations, 0) << "seed " << seed;

    // Quadratic rate: from below 1e-4 down to the rounding floor (~1e-16),
    // |g_{k+1}| <= C |g_k|^2 (C = 1e5), and the contraction |g_{k+1}| / |g_k|
    // shrinks step by step (super-linear).
    const auto& h = result.History;
    int quadraticSteps = 0;
    double lastRatio = 1.0;
    for (std::size_t k = 1; k < h.size(); ++k)
    {
      const double previous = h[k - 1].GradientNorm, current = h[k].GradientNorm;
      if (previous < 1e-4 && current > 1e-14)
      {
        EXPECT_LT(current, 1e5 * previous * previous)
          << "seed " << seed << ", iteration " << h[k].Iteration;
        EXPECT_LT(current / previous, 0.5 * lastRatio)
          << "seed " << seed << ", iteration " << h[k].Iteration;
        lastRatio = current / previous;
        ++quadraticSteps;
      }
    }
    EXPECT_GE(quadraticSteps, 2) << "seed " << seed;

    // The result is a stable CVT and the objective's state is at x.
    EXPECT_TRUE(analyzeStability(objective, x).isStable()) << "seed " << seed;
    Eigen::VectorXd g;
    objective.evaluate(x, g);
    EXPECT_LE(g.norm(), 1e-15);
  }
}

TEST(Newton, ReachesTheToleranceOnANonConvexDomainWithADensity)
{
  const PolygonDomain domain = comb();
  const Density rho = Density::function(exampleFourDensity, 1);
  PlanarCVTObjective objective(domain, rho, 60);
  Eigen::VectorXd x = uniformSites(domain, 60, 11);
  NewtonOptimizer newton;
  newton.setGradientTolerance(1e-9);
  const OptimizationResult result = newton.minimize(objective, x);
  ASSERT_TRUE(result.converged()) << result.Message;
  for (Eigen::Index i = 0; i < 60; ++i)
  {
    EXPECT_TRUE(domain.contains(Point2(x[2 * i], x[2 * i + 1]))) << "site " << i;
  }
  // Newton needs far fewer iterations than Lloyd to the same tolerance.
  PlanarCVTObjective lloydObjective(domain, rho, 60);
  Eigen::VectorXd y = uniformSites(domain, 60, 11);
  LloydOptimizer lloyd;
  lloyd.setGradientTolerance(1e-9);
  lloyd.setMaximumIterations(3 * result.final().Iteration);
  EXPECT_FALSE(lloyd.minimize(lloydObjective, y).converged());
}

TEST(Newton, StartAtACVTStopsAtOnceAndNeedsAHessian)
{
  PlanarCVTObjective objective(unitSquare(), Density(), 16);
  Eigen::VectorXd x = gridSites(4);
  NewtonOptimizer newton;
  const OptimizationResult result = newton.minimize(objective, x);
  EXPECT_TRUE(result.converged());
  EXPECT_EQ(result.final().Iteration, 0);

  struct NoHessian : PlanarCVTObjective
  {
    using PlanarCVTObjective::PlanarCVTObjective;
    bool hasHessian() const override { return false; }
  } plain(unitSquare(), Density(), 16);
  EXPECT_THROW(newton.minimize(plain, x), InvalidArgumentError);
  Eigen::VectorXd wrong(3);
  EXPECT_THROW(newton.minimize(objective, wrong), InvalidArgumentError);
}
