// Planar CVTs computed end to end (PlanarCVTObjective + optimizers) against
// the oracles of DESIGN.md: exact grid CVTs stay put, Lloyd decreases F,
// L-BFGS converges on the paper's Example 3, reaches the paper's Table IV
// tolerance where F no longer resolves progress, and reaches the hexagonal
// optimum G_eff = 5 / (36 sqrt 3) for many sites.
#include "Objective/PlanarCVTObjective.h"

#include "Optimization/LBFGSOptimizer.h"
#include "Optimization/OptimizerFactory.h"
#include "PlanarDomains.h"
#include "Sampling/RandomSites.h"

#include <gtest/gtest.h>

namespace
{
using namespace cvt;
using namespace cvt::testing;

OptimizationResult solve(Method method, const PolygonDomain& domain, const Density& rho,
  Eigen::VectorXd& x, int iterations = 1000, double tolerance = 1e-7)
{
  MethodParameters parameters;
  parameters.MaximumIterations = iterations;
  parameters.GradientTolerance = tolerance;
  PlanarCVTObjective objective(domain, rho, x.size() / 2);
  return makeOptimizer(method, parameters)->minimize(objective, x);
}

constexpr double HexagonalQuantizer = 5.0 / (36.0 * 1.7320508075688772); // 0.0801875
} // namespace

TEST(PlanarCVT, GridStaysAnExactCVTUnderLloydAndLBFGS)
{
  const int k = 8, n = k * k;
  for (Method method : { Method::Lloyd, Method::LBFGS })
  {
    Eigen::VectorXd x = gridSites(k);
    const Eigen::VectorXd start = x;
    const OptimizationResult result = solve(method, unitSquare(), Density(), x);
    EXPECT_EQ(result.Reason, StopReason::GradientTolerance) << toString(method);
    EXPECT_EQ(result.final().Iteration, 0) << toString(method);
    EXPECT_LT((x - start).norm(), 1e-15);
    EXPECT_NEAR(result.final().Energy, 1.0 / (6.0 * n), 1e-16);
  }
}

TEST(PlanarCVT, LloydDecreasesTheEnergyMonotonically)
{
  for (const PolygonDomain& domain : { exampleThreeOctagon(), squareWithTwoHoles(), comb() })
  {
    Eigen::VectorXd x = randomSites(domain, Density(), 300, 4);
    const OptimizationResult result = solve(Method::Lloyd, domain, Density(), x, 60, 0.0);
    ASSERT_EQ(result.History.size(), 61u);
    for (std::size_t k = 1; k < result.History.size(); ++k)
    {
      EXPECT_LE(result.History[k].Energy, result.History[k - 1].Energy * (1.0 + 1e-14))
        << "iteration " << k;
    }
    EXPECT_LT(result.final().Energy, 0.8 * result.History.front().Energy);
    EXPECT_NO_THROW(checkSites(domain, x)); // still inside and distinct
  }
}

TEST(PlanarCVT, LBFGSReachesTheToleranceOnExampleThree)
{
  // Paper Example 3: octagon of circumradius 2, rho = 1, 2000 sites;
  // L-BFGS(7) reaches |grad F| <= 1e-7, F in the paper's range.
  const PolygonDomain domain = exampleThreeOctagon();
  Eigen::VectorXd x = randomSites(domain, Density(), 2000, 1);
  const OptimizationResult result = solve(Method::LBFGS, domain, Density(), x);
  EXPECT_EQ(result.Reason, StopReason::GradientTolerance) << result.Message;
  EXPECT_LE(result.final().GradientNorm, 1e-7);
  // Below Lloyd's F after 1000 iterations (paper: 1.0379564e-2) and above
  // the hexagonal bound 2 G A^2 / n, which no tessellation beats (local
  // minima differ from run to run: the paper's L-BFGS(7) got 1.0369816e-2).
  const double area = domain.area();
  EXPECT_GT(result.final().Energy, 2.0 * HexagonalQuantizer * area * area / 2000);
  EXPECT_LT(result.final().Energy, 1.0385e-2);
  EXPECT_NO_THROW(checkSites(domain, x));
}

TEST(PlanarCVT, LBFGSReachesTableFourToleranceBelowRoundingOfF)
{
  // Paper Table IV: 100 random sites in [-1, 1]^2, stop at |grad F| <=
  // 0.5e-15. F ~ 2.6e-2 then changes by ~1e-30 per step, far below its
  // rounding (~3e-18): the line search must progress on the slopes.
  const PolygonDomain square({ rectangleLoop(-1, -1, 1, 1) });
  const Density rho;
  for (std::uint64_t trial = 1; trial <= 5; ++trial)
  {
    Eigen::VectorXd x = randomSites(square, rho, 100, 1000 + trial);
    PlanarCVTObjective objective(square, rho, 100);
    LBFGSOptimizer optimizer(7);
    optimizer.setGradientTolerance(0.5e-15);
    optimizer.setMaximumIterations(1000);
    const OptimizationResult result = optimizer.minimize(objective, x);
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

TEST(PlanarCVT, LBFGSKeepsSitesInsideANonConvexDomain)
{
  for (const PolygonDomain& domain : { comb(), squareWithTwoHoles() })
  {
    Eigen::VectorXd x = randomSites(domain, Density(), 200, 9);
    const OptimizationResult result = solve(Method::LBFGS, domain, Density(), x, 2000, 1e-8);
    EXPECT_EQ(result.Reason, StopReason::GradientTolerance) << result.Message;
    EXPECT_NO_THROW(checkSites(domain, x));
  }
}

TEST(PlanarCVT, ManySitesApproachTheHexagonalOptimum)
{
  // G_eff = F n / (2 A^2) tends to 5/(36 sqrt 3) (regular hexagons, Gersho's
  // conjecture, proved in 2D by Fejes Tóth); boundary cells keep a finite
  // domain slightly above it.
  const int n = 5000;
  const PolygonDomain domain = unitSquare();
  Eigen::VectorXd x = randomSites(domain, Density(), n, 5);
  const OptimizationResult result = solve(Method::LBFGS, domain, Density(), x, 3000, 1e-9);
  const double g = result.final().Energy * n / 2.0;
  EXPECT_GT(g, HexagonalQuantizer);
  EXPECT_LT(g, 1.02 * HexagonalQuantizer) << "G_eff = " << g;
}

TEST(PlanarCVT, DensityConcentratesTheSites)
{
  // Example 4's density: after L-BFGS, a cell near the peak is much smaller
  // than one in the background (cell size ~ rho^{-1/2} in 2D... by mass:
  // masses equalise far less than areas do).
  cvt::PolygonLoop hexagon = regularPolygonLoop(6, 2.0);
  const PolygonDomain domain({ hexagon });
  const Density rho = Density::function(exampleFourDensity, 1);
  Eigen::VectorXd x = randomSites(domain, rho, 500, 3);
  const OptimizationResult result = solve(Method::LBFGS, domain, rho, x, 400, 1e-7);
  EXPECT_LT(result.final().GradientNorm, 1e-6) << result.Message;
  int nearPeak = 0;
  for (Eigen::Index i = 0; i < 500; ++i)
  {
    nearPeak += Eigen::Vector2d(x[2 * i], x[2 * i + 1]).norm() < 0.3;
  }
  // The peak disk holds ~2% of the area but far more of the sites.
  EXPECT_GT(nearPeak, 50);
}

namespace
{
// [-1,1]^2 without the notch [-0.5,1] x [-0.5,0.5]: a "C" whose centroid
// (-0.15, 0) lies in the notch, outside. With one site F(x) = F(c) +
// m |x - c|^2, so the constrained CVT is the domain point nearest to c:
// (-0.5, 0), on the notch's inner wall, where grad F = 2 m (x - c) points
// out of the domain and is not zero.
PolygonDomain notchedSquare()
{
  return PolygonDomain({ { { -1.0, -1.0 }, { 1.0, -1.0 }, { 1.0, -0.5 }, { -0.5, -0.5 },
    { -0.5, 0.5 }, { 1.0, 0.5 }, { 1.0, 1.0 }, { -1.0, 1.0 } } });
}
} // namespace

TEST(PlanarCVT, ASiteWhoseCentroidIsOutsideConvergesOnTheBoundary)
{
  const PolygonDomain domain = notchedSquare();
  for (const Method method : { Method::LBFGS, Method::Lloyd })
  {
    // From the upper arm the site meets the wall x = -0.5 above the
    // optimum and must slide down along it.
    Eigen::VectorXd x(2);
    x << -0.8, 0.7;
    const OptimizationResult result = solve(method, domain, Density(), x, 200, 1e-10);
    EXPECT_EQ(result.Reason, StopReason::GradientTolerance) << result.Message;
    EXPECT_NEAR(x[0], -0.5, 1e-9);
    EXPECT_NEAR(x[1], 0.0, 1e-7);
    // The full gradient stays 2 m |x - c| = 2 * 2.5 * 0.35.
    PlanarCVTObjective objective(domain, Density(), 1);
    Eigen::VectorXd g;
    objective.evaluate(x, g);
    EXPECT_NEAR(g.norm(), 1.75, 1e-6);
    EXPECT_LT(objective.stationarity(x, g), 1e-10);
  }
}

TEST(PlanarCVT, StationarityDiscountsOnlyTheOutwardPartOnTheBoundary)
{
  const PolygonDomain domain = notchedSquare();
  PlanarCVTObjective objective(domain, Density(), 1);
  Eigen::VectorXd g;
  Eigen::VectorXd x(2);
  x << -0.7, 0.2; // inside: all of g counts
  objective.evaluate(x, g);
  EXPECT_DOUBLE_EQ(objective.stationarity(x, g), g.norm());
  x << -0.5, 0.2; // on the wall x = -0.5 (outward normal +x): g_y counts
  objective.evaluate(x, g);
  EXPECT_GT(-g[0], 0.0); // descent points out, into the notch
  EXPECT_NEAR(objective.stationarity(x, g), std::abs(g[1]), 1e-12);
  x << -0.5, 0.5; // the notch's corner: descent towards c leads out of both walls
  objective.evaluate(x, g);
  EXPECT_EQ(objective.stationarity(x, g), 0.0);
}

namespace
{
// A square with a notch whose inner end is a convex apex of 136 degrees at
// (-0.3, 0), between the walls (-0.5, 0.5)-(-0.3, 0) and (-0.3, 0)-(-0.5, -0.5).
// The centroid, (-0.161, 0), lies in the notch; the domain point nearest
// to it is the apex, so a single site's constrained CVT sits there.
PolygonDomain squareWithApexInNotch()
{
  return PolygonDomain({ { { -1.0, -1.0 }, { 1.0, -1.0 }, { 1.0, -0.5 }, { -0.5, -0.5 },
    { -0.3, 0.0 }, { -0.5, 0.5 }, { 1.0, 0.5 }, { 1.0, 1.0 }, { -1.0, 1.0 } } });
}

// (0, 1), (0, 0), (1, -1), (2, -1), (2, 1): at the origin the walls x = 0
// (outward normal (-1, 0)) and y = -x (outward normal -(1, 1)/sqrt 2) meet
// at a convex corner of 135 degrees.
PolygonDomain obtuseCorner()
{
  return PolygonDomain({ { { 0.0, 1.0 }, { 0.0, 0.0 }, { 1.0, -1.0 }, { 2.0, -1.0 }, { 2.0, 1.0 } } });
}
} // namespace

TEST(PlanarCVT, StationarityAtAnObtuseCornerIsTheProjectionOntoItsCone)
{
  const PolygonDomain domain = obtuseCorner();
  PlanarCVTObjective objective(domain, Density(), 1);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  Eigen::VectorXd g(2);
  // Descent (-1, -3) points out of both walls; its nearest admissible
  // direction slides along y = -x: (1, -1), of length sqrt 2.
  g << 1.0, 3.0;
  EXPECT_NEAR(objective.stationarity(x, g), std::sqrt(2.0), 1e-12);
  // Descent (-2, -1): both walls' lines project it out of the other wall,
  // so no admissible direction descends: the corner is a KKT point.
  g << 2.0, 1.0;
  EXPECT_EQ(objective.stationarity(x, g), 0.0);
  // Descent (-1, 3) leaves only through x = 0: it slides up along it.
  g << 1.0, -3.0;
  EXPECT_NEAR(objective.stationarity(x, g), 3.0, 1e-12);
}

TEST(PlanarCVT, BlockedSitesNeverTurnUphillAtAnObtuseCorner)
{
  // A site in the corner whose raw descent points out of both walls: the
  // direction it is left with must not ascend (it used to: removing the
  // outward parts wall after wall turned (-2, -1) into (0.5, -0.5)).
  const PolygonDomain domain = obtuseCorner();
  PlanarCVTObjective objective(domain, Density(), 2);
  Eigen::VectorXd x(4);
  x << 0.0, 0.0, 1.5, 0.0;
  Eigen::VectorXd g;
  objective.evaluate(x, g);
  const Eigen::Vector2d towardsCorner(2.0, 1.0);
  for (const double t : { 1e-6, 1e-3, 1.0 })
  {
    Eigen::VectorXd d(4);
    d << -towardsCorner.x(), -towardsCorner.y(), -g[2], -g[3];
    ASSERT_GE(objective.freezeBlockedSites(x, d, t), 1);
    EXPECT_LE(towardsCorner.dot(d.head<2>()), 0.0) << "t = " << t << ", d = " << d.head<2>().transpose();
  }
}

TEST(PlanarCVT, ASiteWhoseNearestDomainPointIsAnObtuseApexConvergesThere)
{
  const PolygonDomain domain = squareWithApexInNotch();
  for (const Method method : { Method::LBFGS, Method::Lloyd })
  {
    Eigen::VectorXd x(2);
    x << -0.8, 0.7;
    const OptimizationResult result = solve(method, domain, Density(), x, 300, 1e-10);
    SCOPED_TRACE(toString(method));
    EXPECT_EQ(result.Reason, StopReason::GradientTolerance) << result.Message;
    EXPECT_NEAR(x[0], -0.3, 1e-7);
    EXPECT_NEAR(x[1], 0.0, 1e-7);
  }
}

namespace
{
// A main island with a staircase coast and twelve small square islands
// around it: many cells span several islands, their centroids lie in the
// water, and their sites end pressed against the coasts.
PolygonDomain archipelago()
{
  std::vector<PolygonLoop> loops = { { { 0.0, 0.0 }, { 4.0, 0.0 }, { 4.0, 1.0 }, { 3.5, 1.0 },
    { 3.5, 2.0 }, { 4.0, 2.0 }, { 4.0, 4.0 }, { 2.0, 4.0 }, { 2.0, 3.5 }, { 1.0, 3.5 },
    { 1.0, 4.0 }, { 0.0, 4.0 } } };
  for (int k = 0; k < 12; ++k)
  {
    const double angle = 2.0 * 3.141592653589793 * k / 12.0;
    const Point2 c(2.0 + 3.2 * std::cos(angle), 2.0 + 3.2 * std::sin(angle));
    const double h = 0.2;
    loops.push_back({ c + Point2(-h, -h), c + Point2(h, -h), c + Point2(h, h), c + Point2(-h, h) });
  }
  return PolygonDomain(loops);
}
} // namespace

TEST(PlanarCVT, LBFGSConvergesWithSitesPressedAgainstIslandCoasts)
{
  // The normal forces on the pressed sites, which no step can relieve, must
  // not enter the other sites' quasi-Newton directions (feasibleGradient):
  // with them, L-BFGS reset its memory dozens of times and took 827 and
  // more than 1000 iterations for these two starts.
  const PolygonDomain domain = archipelago();
  for (const std::uint64_t seed : { 0u, 2u })
  {
    Eigen::VectorXd x = randomSites(domain, Density(), 40, seed);
    const OptimizationResult result = solve(Method::LBFGS, domain, Density(), x, 600, 1e-7);
    EXPECT_EQ(result.Reason, StopReason::GradientTolerance) << "seed " << seed << ": " << result.Message;
  }
}

TEST(PlanarCVT, ReportedStationarityIsTheFeasibleGradientsNorm)
{
  // L-BFGS reports |feasibleGradient()| as |grad F|; it must be the
  // objective's stationarity() at the result, which with sites pressed
  // against the coasts is far below |g|.
  const PolygonDomain domain = archipelago();
  Eigen::VectorXd x = randomSites(domain, Density(), 40, 0);
  PlanarCVTObjective objective(domain, Density(), 40);
  LBFGSOptimizer optimizer(7);
  optimizer.setMaximumIterations(600);
  optimizer.setGradientTolerance(1e-7);
  const OptimizationResult result = optimizer.minimize(objective, x);
  Eigen::VectorXd g(x.size()), feasible;
  objective.evaluate(x, g);
  objective.feasibleGradient(x, g, feasible);
  EXPECT_EQ(result.History.back().GradientNorm, objective.stationarity(x, g));
  EXPECT_EQ(objective.stationarity(x, g), feasible.norm());
  EXPECT_GT(g.norm(), 1e3 * result.History.back().GradientNorm);
}
