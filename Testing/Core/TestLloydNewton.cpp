// Lloyd–Newton (paper §5.2): the Jacobian of X - T(X) derived from the
// Hessian against finite differences, the method's convergence, and the
// infinite loop of the §5.2 flow reported as a failure in bounded time.
#include "Optimization/LloydNewtonOptimizer.h"

#include "Common/Errors.h"
#include "Objective/PlanarCVTObjective.h"
#include "Optimization/LloydMapJacobian.h"
#include "Optimization/Stability.h"
#include "PlanarDomains.h"
#include "Sampling/RandomSites.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

namespace
{
using namespace cvt;
using namespace cvt::testing;

struct DensityCase
{
  const char* Name;
  Density Rho;
};

/// Central differences of the masses and of G(X) = X - c(X), step h (in a
/// convex domain the Lloyd map is the centroids).
void finiteDifferences(PlanarCVTObjective& objective, Eigen::VectorXd x, double h,
  Eigen::MatrixXd& massJacobian, Eigen::MatrixXd& residualJacobian)
{
  const Eigen::Index n = x.size();
  massJacobian.resize(n / 2, n);
  residualJacobian.resize(n, n);
  Eigen::VectorXd g;
  for (Eigen::Index k = 0; k < n; ++k)
  {
    const double xk = x[k];
    x[k] = xk + h;
    objective.evaluate(x, g);
    const Eigen::VectorXd mp = objective.masses(), gp = x - objective.centroids();
    x[k] = xk - h;
    objective.evaluate(x, g);
    const Eigen::VectorXd mm = objective.masses(), gm = x - objective.centroids();
    x[k] = xk;
    massJacobian.col(k) = (mp - mm) / (2.0 * h);
    residualJacobian.col(k) = (gp - gm) / (2.0 * h);
  }
}
} // namespace

TEST(LloydMapJacobian, MatchesFiniteDifferencesAwayFromACVT)
{
  // At random sites (x_i != c_i, so the mass-gradient term of
  // H = 2 M J_G + 2 R matters) in the octagon, for a constant and a
  // non-constant density.
  const PolygonDomain domain = exampleThreeOctagon();
  const std::vector<DensityCase> densities = { { "constant", Density::constant(1.5) },
    { "Example 4", Density::function(exampleFourDensity, 3) } };
  for (const DensityCase& density : densities)
  {
    PlanarCVTObjective objective(domain, density.Rho, 25);
    const Eigen::VectorXd x = uniformSites(domain, 25, 13);
    Eigen::VectorXd g;
    Eigen::SparseMatrix<double> h;
    objective.evaluate(x, g, &h);
    const Eigen::VectorXd masses = objective.masses(), centroids = objective.centroids();
    const Eigen::MatrixXd dm = Eigen::MatrixXd(massGradient(h, x, 2));
    const Eigen::MatrixXd jg =
      Eigen::MatrixXd(lloydResidualJacobian(h, x, masses, centroids, 2));
    ASSERT_GT((x - centroids).norm(), 0.1); // far from a CVT

    Eigen::MatrixXd fdMass, fdResidual;
    finiteDifferences(objective, x, 1e-6 * 4.0, fdMass, fdResidual);
    EXPECT_LT((dm - fdMass).norm() / fdMass.norm(), 1e-5) << density.Name;
    EXPECT_LT((jg - fdResidual).norm() / fdResidual.norm(), 1e-5) << density.Name;

    // The identity itself: H = 2 M J_G + 2 R, R_ij = (x_i - c_i) (dm_i/dx_j)^T.
    Eigen::MatrixXd rebuilt = Eigen::MatrixXd::Zero(x.size(), x.size());
    for (Eigen::Index r = 0; r < x.size(); ++r)
    {
      rebuilt.row(r) = 2.0 * masses[r / 2] * jg.row(r) + 2.0 * (x[r] - centroids[r]) * dm.row(r / 2);
    }
    EXPECT_LT((rebuilt - Eigen::MatrixXd(h)).norm(), 1e-12 * Eigen::MatrixXd(h).norm());
  }
}

TEST(LloydNewton, ConvergesQuadraticallyAfterLloyd)
{
  // Small epsilon: Lloyd does most of the work, Newton finishes in a few
  // quadratic steps to |grad F| <= 1e-15 (the Table IV setting: [-1,1]^2).
  const PolygonDomain square({ rectangleLoop(-1, -1, 1, 1) });
  PlanarCVTObjective objective(square, Density(), 30);
  Eigen::VectorXd x = uniformSites(square, 30, 2);
  LloydNewtonOptimizer method(1e-9);
  method.setGradientTolerance(1e-15);
  method.setMaximumIterations(5000);
  const OptimizationResult result = method.minimize(objective, x);
  ASSERT_TRUE(result.converged()) << result.Message;
  EXPECT_GT(method.statistics().LloydIterations, 10);
  EXPECT_LE(method.statistics().NewtonIterations, 6);
  EXPECT_GE(method.statistics().NewtonSteps, 1);
  EXPECT_EQ(static_cast<int>(result.History.size()) - 1,
    method.statistics().LloydIterations + method.statistics().NewtonSteps);
}

TEST(LloydNewton, TheInfiniteLoopOfTheFlowIsAFailureInBoundedTime)
{
  // A large epsilon switches to Newton at random sites: its first step throws
  // several sites out, the flow goes back to Lloyd, whose test passes at the
  // same sites — the loop of §5.2, stopped at once.
  const PolygonDomain square({ rectangleLoop(-1, -1, 1, 1) });
  PlanarCVTObjective objective(square, Density(), 100);
  const Eigen::VectorXd start = uniformSites(square, 100, 1);
  Eigen::VectorXd x = start;
  LloydNewtonOptimizer method(10.0); // larger than any site-centroid distance
  method.setGradientTolerance(0.5e-15);
  method.setMaximumIterations(100000);
  const OptimizationResult result = method.minimize(objective, x);
  EXPECT_EQ(result.Reason, StopReason::Failure) << result.Message;
  EXPECT_NE(result.Message.find("infinite loop"), std::string::npos) << result.Message;
  EXPECT_EQ(method.statistics().LloydIterations, 0);
  EXPECT_GE(method.statistics().ReturnsToLloyd, 1);
  EXPECT_LT(result.History.size(), 1000u);
  // No Newton step left the domain.
  for (Eigen::Index i = 0; i < 100; ++i)
  {
    EXPECT_TRUE(square.contains(Point2(x[2 * i], x[2 * i + 1])));
  }
}

TEST(LloydNewton, TheLoopOccursInTheTableIVSetting)
{
  // Table IV's setting with epsilon = 1e-5 (the paper: 96 failures in 100):
  // trial 1 alternates Lloyd and Newton phases, then closes the loop.
  const PolygonDomain square({ rectangleLoop(-1, -1, 1, 1) });
  PlanarCVTObjective objective(square, Density(), 100);
  Eigen::VectorXd x = randomSites(square, Density(), 100, 1);
  LloydNewtonOptimizer method(1e-5);
  method.setGradientTolerance(0.5e-15);
  method.setMaximumIterations(20000);
  const OptimizationResult result = method.minimize(objective, x);
  EXPECT_EQ(result.Reason, StopReason::Failure) << result.Message;
  EXPECT_NE(result.Message.find("infinite loop"), std::string::npos) << result.Message;
  EXPECT_GT(method.statistics().LloydIterations, 0);
  EXPECT_GT(method.statistics().NewtonIterations, 0);
  EXPECT_GE(method.statistics().ReturnsToLloyd, 2);
  EXPECT_LT(result.History.size(), 2000u);
}

TEST(LloydNewton, TheSwitchMeasureDecidesWhenNewtonStarts)
{
  // 1/2 sum |c - x|^2 (default) is about the square of max |c - x|: for the
  // same epsilon it switches to Newton after far fewer Lloyd iterations.
  const PolygonDomain square({ rectangleLoop(-1, -1, 1, 1) });
  int lloyd[2];
  int k = 0;
  for (auto measure : { LloydNewtonOptimizer::SwitchMeasure::HalfSquaredResidual,
         LloydNewtonOptimizer::SwitchMeasure::LargestSiteMove })
  {
    PlanarCVTObjective objective(square, Density(), 30);
    Eigen::VectorXd x = uniformSites(square, 30, 2);
    LloydNewtonOptimizer method(1e-8);
    EXPECT_EQ(method.switchMeasure(), LloydNewtonOptimizer::SwitchMeasure::HalfSquaredResidual);
    method.setSwitchMeasure(measure);
    method.setGradientTolerance(1e-14);
    method.setMaximumIterations(5000);
    const OptimizationResult result = method.minimize(objective, x);
    EXPECT_TRUE(result.converged()) << result.Message;
    lloyd[k++] = method.statistics().LloydIterations;
  }
  EXPECT_LT(lloyd[0], lloyd[1]);
}

TEST(LloydNewton, RejectsBadParameters)
{
  EXPECT_THROW(LloydNewtonOptimizer(0.0), InvalidArgumentError);
  EXPECT_THROW(LloydNewtonOptimizer(std::nan("")), InvalidArgumentError);
  LloydNewtonOptimizer method;
  EXPECT_THROW(method.setSwitchTolerance(-1.0), InvalidArgumentError);
  struct NoHessian : PlanarCVTObjective
  {
    using PlanarCVTObjective::PlanarCVTObjective;
    bool hasHessian() const override { return false; }
  } plain(unitSquare(), Density(), 4);
  Eigen::VectorXd x = gridSites(2);
  EXPECT_THROW(method.minimize(plain, x), InvalidArgumentError);
}
