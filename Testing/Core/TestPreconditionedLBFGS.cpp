// P-L-BFGS(M, T) (paper §4.3): the H0 solve is positive definite even where
// the Hessian is indefinite, it is refreshed every T iterations and kept in
// between (paper step 5), and the method reaches the tolerance.
#include "Optimization/PreconditionedInverseHessian.h"

#include "Common/Errors.h"
#include "Objective/PlanarCVTObjective.h"
#include "Optimization/LBFGSOptimizer.h"
#include "Optimization/OptimizerFactory.h"
#include "Optimization/Stability.h"
#include "PlanarDomains.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

namespace
{
using namespace cvt;
using namespace cvt::testing;
} // namespace

TEST(PreconditionedInverseHessian, SolveIsPositiveDefiniteWhereTheHessianIsIndefinite)
{
  const PolygonDomain domain = exampleThreeOctagon();
  PlanarCVTObjective objective(domain, Density(), 80);
  const Eigen::VectorXd x = uniformSites(domain, 80, 21);
  ASSERT_EQ(analyzeStability(objective, x).Kind, CriticalPointKind::Unstable);
  Eigen::VectorXd g;
  objective.evaluate(x, g);

  PreconditionedInverseHessian h0(5);
  EXPECT_EQ(h0.prepare(objective, 0, x, g, nullptr, nullptr), 1); // one evaluation
  EXPECT_EQ(h0.refreshes(), 1);
  EXPECT_EQ(h0.shiftedRefreshes(), 1);
  Eigen::MatrixXd applied(x.size(), x.size());
  Eigen::VectorXd column;
  for (Eigen::Index k = 0; k < x.size(); ++k)
  {
    h0.apply(Eigen::VectorXd::Unit(x.size(), k), column);
    applied.col(k) = column;
  }
  EXPECT_LT((applied - applied.transpose()).norm(), 1e-9 * applied.norm());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (applied + applied.transpose()))
              .eigenvalues()
              .minCoeff(),
    0.0);
  const double curvature = g.dot(applied * g);
  EXPECT_TRUE(std::isfinite(curvature));
  EXPECT_GT(curvature, 0.0); // -H0 g descends
}

TEST(PreconditionedInverseHessian, RefreshesEveryTIterationsAndKeepsTheFactorInBetween)
{
  const PolygonDomain domain = exampleThreeOctagon();
  PlanarCVTObjective objective(domain, Density(), 50);
  Eigen::VectorXd x = uniformSites(domain, 50, 3), g;
  objective.evaluate(x, g);
  PreconditionedInverseHessian h0(3);
  Eigen::VectorXd d0, d1;
  const Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(x.size(), -1.0, 2.0);
  std::vector<int> evaluations;
  for (int k = 0; k < 7; ++k)
  {
    // Move the sites a little each "iteration": a refresh sees a new Hessian.
    if (k > 0)
    {
      x += 1e-3 * r.cwiseProduct(Eigen::VectorXd::Constant(x.size(), 0.1));
    }
    if (h0.prepare(objective, k, x, g, nullptr, nullptr) > 0)
    {
      evaluations.push_back(k);
    }
    h0.apply(r, k % 3 == 0 ? d0 : d1);
    if (k % 3 != 0)
    {
      // Between refreshes the paper's step (5) solves with the last Ĥ.
      EXPECT_TRUE(d1 == d0) << "iteration " << k;
    }
  }
  EXPECT_EQ(evaluations, (std::vector<int>{ 0, 3, 6 }));
  EXPECT_EQ(h0.refreshes(), 3);
  EXPECT_EQ(h0.describe(), ",3");
  EXPECT_THROW(PreconditionedInverseHessian(-1), InvalidArgumentError);
}

TEST(PreconditionedLBFGS, ReachesTheToleranceOnAModerateProblem)
{
  // 300 sites in the octagon, and 120 in the non-convex comb with Example 4's
  // density: P-L-BFGS(20,20), (20,5) and Newton reach |grad F| <= 1e-7.
  struct Case
  {
    const char* Name;
    PolygonDomain Domain;
    Density Rho;
    int Sites;
  };
  const std::vector<Case> cases = { { "octagon", exampleThreeOctagon(), Density(), 300 },
    { "comb", comb(), Density::function(exampleFourDensity, 1), 120 } };
  for (const Case& c : cases)
  {
    for (const auto& [method, period] : { std::pair{ Method::PLBFGS, 20 },
           std::pair{ Method::PLBFGS, 5 }, std::pair{ Method::Newton, 0 } })
    {
      MethodParameters p;
      p.LBFGSMemory = 20;
      p.HessianUpdatePeriod = period;
      p.GradientTolerance = 1e-7;
      const auto optimizer = makeOptimizer(method, p);
      PlanarCVTObjective objective(c.Domain, c.Rho, c.Sites);
      Eigen::VectorXd x = uniformSites(c.Domain, c.Sites, 17);
      const OptimizationResult result = optimizer->minimize(objective, x);
      EXPECT_TRUE(result.converged()) << c.Name << ", " << optimizer->name() << ": " << result.Message;
      EXPECT_LE(result.final().GradientNorm, 1e-7) << c.Name << ", " << optimizer->name();
      for (Eigen::Index i = 0; i < c.Sites; ++i)
      {
        ASSERT_TRUE(c.Domain.contains(Point2(x[2 * i], x[2 * i + 1])))
          << c.Name << ", " << optimizer->name() << ", site " << i;
      }
    }
  }
}

TEST(PreconditionedLBFGS, AnOptimizerRunTwiceRepeatsItsRun)
{
  // The optimizer keeps its correction pairs and the factor's buffers from
  // one run to the next (also across a problem of another size): each run
  // is bit for bit that of a new optimizer.
  const PolygonDomain domain = exampleThreeOctagon();
  const auto solve = [&](Optimizer& optimizer, int sites, Eigen::VectorXd& x) {
    PlanarCVTObjective objective(domain, Density(), sites);
    x = uniformSites(domain, sites, 23);
    return optimizer.minimize(objective, x);
  };
  for (Method method : { Method::PLBFGS, Method::LBFGS })
  {
    MethodParameters p;
    p.LBFGSMemory = 20;
    p.HessianUpdatePeriod = 5;
    p.GradientTolerance = 1e-9;
    const auto reused = makeOptimizer(method, p);
    Eigen::VectorXd first, other, second, reference;
    const OptimizationResult a = solve(*reused, 120, first);
    solve(*reused, 90, other);
    const OptimizationResult b = solve(*reused, 120, second);
    const OptimizationResult c = solve(*makeOptimizer(method, p), 120, reference);
    ASSERT_TRUE(a.converged()) << reused->name() << ": " << a.Message;
    for (const auto* run : { &b, &c })
    {
      ASSERT_EQ(run->History.size(), a.History.size()) << reused->name();
      for (std::size_t i = 0; i < a.History.size(); ++i)
      {
        EXPECT_EQ(run->History[i].Energy, a.History[i].Energy) << reused->name() << ", iteration " << i;
        EXPECT_EQ(run->History[i].Evaluations, a.History[i].Evaluations) << reused->name();
      }
    }
    EXPECT_TRUE(second == first) << reused->name();
    EXPECT_TRUE(reference == first) << reused->name();
  }
}

namespace
{
/// The preconditioner without the hand-over: every refresh evaluates the
/// objective itself, as before offerHessian() existed.
class EvaluatingPreconditioner : public InitialInverseHessian
{
public:
  explicit EvaluatingPreconditioner(int period)
    : Inner(period)
  {
  }
  int prepare(Objective& objective, int k, const Eigen::VectorXd& x, const Eigen::VectorXd& g,
    const VectorView* s, const VectorView* y) override
  {
    return Inner.prepare(objective, k, x, g, s, y);
  }
  void apply(const Eigen::VectorXd& r, Eigen::VectorXd& d) const override { Inner.apply(r, d); }
  std::string describe() const override { return Inner.describe(); }
  PreconditionedInverseHessian Inner;
};
} // namespace

TEST(PreconditionedInverseHessian, HessianOfTheLineSearchsEvaluationEqualsAFreshOne)
{
  // The Hessian handed over comes from the objective's evaluation at the
  // accepted trial point, after the evaluations before it (the triangulation
  // repaired from them), not from a fresh objective at that point.
  const PolygonDomain domain = exampleThreeOctagon();
  const int n = 150;
  const Eigen::VectorXd x0 = uniformSites(domain, n, 31);
  PlanarCVTObjective kept(domain, Density(), n);
  Eigen::VectorXd g, gFresh, x = x0;
  Eigen::SparseMatrix<double> h, hFresh;
  kept.evaluate(x, g);
  for (int step = 1; step <= 4; ++step)
  {
    kept.lloydMap(x, x); // the sites move, the Delaunay graph changes
    kept.evaluate(x, g, &h);
    PlanarCVTObjective fresh(domain, Density(), n);
    fresh.evaluate(x, gFresh, &hFresh);
    ASSERT_EQ(h.rows(), hFresh.rows());
    EXPECT_LE((Eigen::MatrixXd(h) - Eigen::MatrixXd(hFresh)).norm(), 1e-12 * Eigen::MatrixXd(hFresh).norm())
      << "step " << step;
    EXPECT_LE((g - gFresh).norm(), 1e-12 * gFresh.norm()) << "step " << step;
  }
}

TEST(PreconditionedLBFGS, RefreshesFromTheLineSearchsEvaluationWithTheSameIterates)
{
  // P-L-BFGS takes the Hessian at x_k from the evaluation that produced x_k
  // (offerHessian) instead of evaluating x_k again: the same iterates, one
  // evaluation fewer per refresh.
  const PolygonDomain domain = exampleThreeOctagon();
  const int sites = 200;
  const auto run = [&](std::shared_ptr<InitialInverseHessian> h0, Eigen::VectorXd& x) {
    LBFGSOptimizer optimizer(20);
    optimizer.setInitialInverseHessian(std::move(h0));
    optimizer.setGradientTolerance(1e-9);
    PlanarCVTObjective objective(domain, Density(), sites);
    x = uniformSites(domain, sites, 41);
    return optimizer.minimize(objective, x);
  };
  const auto handedOver = std::make_shared<PreconditionedInverseHessian>(5);
  const auto evaluating = std::make_shared<EvaluatingPreconditioner>(5);
  Eigen::VectorXd a, b;
  const OptimizationResult ra = run(handedOver, a);
  const OptimizationResult rb = run(evaluating, b);
  ASSERT_TRUE(ra.converged()) << ra.Message;
  ASSERT_EQ(ra.History.size(), rb.History.size());
  for (std::size_t i = 0; i < ra.History.size(); ++i)
  {
    EXPECT_EQ(ra.History[i].Energy, rb.History[i].Energy) << "iteration " << i;
    EXPECT_EQ(ra.History[i].GradientNorm, rb.History[i].GradientNorm) << "iteration " << i;
  }
  EXPECT_TRUE(a == b);
  ASSERT_GT(handedOver->refreshes(), 2);
  EXPECT_EQ(handedOver->refreshes(), evaluating->Inner.refreshes());
  EXPECT_EQ(rb.final().Evaluations - ra.final().Evaluations, handedOver->refreshes());
}
