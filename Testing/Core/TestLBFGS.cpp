// L-BFGS(M): convergence to known minimisers (quadratics, Rosenbrock, the 1D
// CVT), finite termination with exact line searches, the domain step
// control, rounding-level progress, failure and abort paths, the pluggable
// H0, history bookkeeping, and determinism.
#include "AnalyticObjectives.h"

#include "Common/Errors.h"
#include "Optimization/LBFGSOptimizer.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

namespace
{

using cvt::LBFGSOptimizer;
using cvt::OptimizationResult;
using cvt::StopReason;
using cvt::testing::IntervalCVTObjective;
using cvt::testing::QuadraticObjective;
using cvt::testing::RosenbrockObjective;

Eigen::VectorXd randomVector(Eigen::Index n, double lo, double hi, std::uint64_t seed)
{
  cvt::RandomGenerator random(seed);
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i)
  {
    v[i] = random.uniform(lo, hi);
  }
  return v;
}

/// Rows numbered 0, 1, 2, ...; evaluations and seconds nondecreasing;
/// gradient norms and energies finite.
void expectConsistentHistory(const OptimizationResult& result)
{
  ASSERT_FALSE(result.History.empty());
  EXPECT_FALSE(result.Message.empty());
  for (std::size_t i = 0; i < result.History.size(); ++i)
  {
    const auto& row = result.History[i];
    EXPECT_EQ(row.Iteration, static_cast<int>(i));
    EXPECT_TRUE(std::isfinite(row.Energy));
    EXPECT_TRUE(std::isfinite(row.GradientNorm));
    EXPECT_GE(row.Evaluations, 1);
    if (i > 0)
    {
      const auto& previous = result.History[i - 1];
      EXPECT_GT(row.Evaluations, previous.Evaluations) << "every iteration evaluates";
      EXPECT_GE(row.Seconds, previous.Seconds);
    }
  }
}

/// F never rises above the previous value by more than rounding.
void expectMonotoneEnergy(const OptimizationResult& result, double relative = 1e-12)
{
  for (std::size_t i = 1; i < result.History.size(); ++i)
  {
    EXPECT_LE(result.History[i].Energy,
      result.History[i - 1].Energy + relative * std::abs(result.History[i - 1].Energy))
      << "iteration " << i;
  }
}

TEST(LBFGS, ConvergesOnIllConditionedQuadratic)
{
  const int n = 60;
  QuadraticObjective objective(QuadraticObjective::randomSPD(n, 1e-2, 10.0, 1),
    randomVector(n, -1.0, 1.0, 2), 2);
  Eigen::VectorXd x = randomVector(n, -3.0, 3.0, 3);
  LBFGSOptimizer optimizer(7);
  optimizer.setGradientTolerance(1e-10);
  const OptimizationResult result = optimizer.minimize(objective, x);

  EXPECT_EQ(result.Reason, StopReason::GradientTolerance) << result.Message;
  EXPECT_TRUE(result.converged());
  EXPECT_LE(result.final().GradientNorm, 1e-10);
  // |x - x*| <= |g| / lambda_min.
  EXPECT_LE((x - objective.minimiser()).norm(), 1e-10 / 1e-2 * (1 + 1e-6));
  EXPECT_NEAR(result.final().GradientNorm,
    (objective.matrix() * (x - objective.minimiser())).norm(), 1e-14);
  expectConsistentHistory(result);
  expectMonotoneEnergy(result);
  EXPECT_EQ(result.final().Evaluations, objective.Evaluations);
  EXPECT_EQ(objective.LastX, x) << "the objective's state must belong to the result";
  EXPECT_EQ(optimizer.name(), "L-BFGS(7)");
}

TEST(LBFGS, TerminatesInAboutNIterationsWithFullMemoryAndExactSearch)
{
  // With M >= n and exact line searches L-BFGS is BFGS, which on a
  // quadratic generates conjugate directions: done after n steps.
  const int n = 12;
  QuadraticObjective objective(QuadraticObjective::randomSPD(n, 0.1, 10.0, 11),
    randomVector(n, -1.0, 1.0, 12));
  Eigen::VectorXd x = randomVector(n, -2.0, 2.0, 13);
  LBFGSOptimizer optimizer(n);
  optimizer.lineSearchParameters().Curvature = 1e-10; // an exact line search
  optimizer.setGradientTolerance(1e-9);
  const OptimizationResult result = optimizer.minimize(objective, x);
  EXPECT_EQ(result.Reason, StopReason::GradientTolerance) << result.Message;
  EXPECT_LE(result.History.back().Iteration, n + 1);

  EXPECT_LE((x - objective.minimiser()).norm(), 1e-9 / 0.1);
}

TEST(LBFGS, MinimisesRosenbrockFromTheStandardStart)
{
  RosenbrockObjective objective(1);
  Eigen::VectorXd x(2);
  x << -1.2, 1.0;
  LBFGSOptimizer optimizer(5);
  optimizer.setGradientTolerance(1e-9);
  optimizer.setMaximumIterations(200);
  const OptimizationResult result = optimizer.minimize(objective, x);
  EXPECT_EQ(result.Reason, StopReason::GradientTolerance) << result.Message;
  EXPECT_NEAR(x[0], 1.0, 1e-8);
  EXPECT_NEAR(x[1], 1.0, 1e-8);
  EXPECT_LE(result.final().Energy, 1e-16);
  expectConsistentHistory(result);
  expectMonotoneEnergy(result);

  // Extended Rosenbrock in 40 variables, from (-1.2, 1) in every pair.
  RosenbrockObjective extended(20);
  Eigen::VectorXd y(40);
  for (int i = 0; i < 20; ++i)
  {
    y[2 * i] = -1.2;
    y[2 * i + 1] = 1.0;
  }
  const OptimizationResult extendedResult = optimizer.minimize(extended, y);
  EXPECT_EQ(extendedResult.Reason, StopReason::GradientTolerance) << extendedResult.Message;
  EXPECT_LE((y - Eigen::VectorXd::Ones(40)).lpNorm<Eigen::Infinity>(), 1e-8);
}

TEST(LBFGS, FindsTheOneDimensionalCVT)
{
  // A real CVT energy (piecewise in the site order) with step control.
  IntervalCVTObjective objective(40, 2.0);
  Eigen::VectorXd x = randomVector(40, 0.0, 2.0, 5);
  LBFGSOptimizer optimizer(7);
  optimizer.setGradientTolerance(1e-12);
  const OptimizationResult result = optimizer.minimize(objective, x);
  EXPECT_EQ(result.Reason, StopReason::GradientTolerance) << result.Message;
  EXPECT_FALSE(objective.EvaluatedOutside);
  std::sort(x.data(), x.data() + x.size());
  EXPECT_LE((x - objective.exactCVT()).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_NEAR(result.final().Energy, objective.exactEnergy(), 1e-13);
  expectMonotoneEnergy(result);
}

TEST(LBFGS, StepControlKeepsIteratesInsideTheBox)
{
  // The unconstrained minimiser lies outside [-1, 1]^n: the step control
  // must stop the iterates at the boundary, never evaluate outside, and end.
  const int n = 20;
  QuadraticObjective objective(QuadraticObjective::randomSPD(n, 0.5, 5.0, 21),
    randomVector(n, 1.5, 3.0, 22));
  objective.setBox(-1.0, 1.0);
  Eigen::VectorXd x = randomVector(n, -0.5, 0.5, 23);
  const double f0 = [&] {
    Eigen::VectorXd g;
    QuadraticObjective probe(objective.matrix(), objective.minimiser());
    return probe.evaluate(x, g);
  }();
  LBFGSOptimizer optimizer(7);
  optimizer.setMaximumIterations(500);
  const OptimizationResult result = optimizer.minimize(objective, x);

  EXPECT_FALSE(objective.EvaluatedOutside);
  EXPECT_TRUE((x.array() >= -1.0).all() && (x.array() <= 1.0).all());
  EXPECT_EQ(result.Reason, StopReason::NoSufficientDecrease) << result.Message;
  EXPECT_NE(result.Message.find("step control"), std::string::npos) << result.Message;
  // Ends on the boundary (a coordinate at +-1) having decreased F.
  EXPECT_NEAR(x.cwiseAbs().maxCoeff(), 1.0, 1e-12);
  EXPECT_LT(result.final().Energy, f0);
  expectConsistentHistory(result);
  expectMonotoneEnergy(result);
  EXPECT_EQ(objective.LastX, x);
}

TEST(LBFGS, ProgressesWhenEnergyChangesOnlyAtRoundingLevel)
{
  // F = 1e-2 + e^T A e / 2 with a few ulps of deterministic noise on F, and
  // eigenvalues like 2 m_i of a CVT: below |g| ~ 1e-7 the decrease per step
  // is under the noise, yet L-BFGS must go on to |g| <= 1e-14 using the
  // slopes (paper Table IV stops at 0.5e-15).
  const int n = 40;
  QuadraticObjective objective(QuadraticObjective::randomSPD(n, 5e-3, 5e-2, 31),
    randomVector(n, -1.0, 1.0, 32), 2, 1e-2);
  objective.setNoiseUlps(4.0);
  Eigen::VectorXd x = objective.minimiser() + randomVector(n, -0.05, 0.05, 33);
  LBFGSOptimizer optimizer(7);
  optimizer.setGradientTolerance(1e-14);
  const OptimizationResult result = optimizer.minimize(objective, x);
  EXPECT_EQ(result.Reason, StopReason::GradientTolerance) << result.Message;
  EXPECT_LE(result.final().GradientNorm, 1e-14);
  expectMonotoneEnergy(result);
}

TEST(LBFGS, WrongGradientStopsWithNoSufficientDecrease)
{
  // The reported gradient points uphill: every "descent" direction ascends.
  const int n = 10;
  QuadraticObjective objective(QuadraticObjective::randomSPD(n, 1.0, 2.0, 41),
    Eigen::VectorXd::Zero(n));
  objective.setWrongGradientSign(true);
  Eigen::VectorXd x = randomVector(n, -1.0, 1.0, 42);
  const Eigen::VectorXd start = x;
  LBFGSOptimizer optimizer;
  const OptimizationResult result = optimizer.minimize(objective, x);
  EXPECT_EQ(result.Reason, StopReason::NoSufficientDecrease) << result.Message;
  EXPECT_EQ(x, start);
  EXPECT_EQ(result.History.size(), 1u);
  EXPECT_EQ(objective.LastX, x) << "re-evaluated at the result";
  EXPECT_LE(objective.Evaluations, 1 + 2 * 21 + 1);
}

TEST(LBFGS, StopsAtTheStartWhenAlreadyConverged)
{
  IntervalCVTObjective objective(8, 1.0);
  Eigen::VectorXd x = objective.exactCVT();
  LBFGSOptimizer optimizer;
  const OptimizationResult result = optimizer.minimize(objective, x);
  EXPECT_EQ(result.Reason, StopReason::GradientTolerance);
  EXPECT_EQ(result.History.size(), 1u);
  EXPECT_EQ(objective.Evaluations, 1);
  EXPECT_EQ(x, objective.exactCVT());
}

TEST(LBFGS, HonoursTheIterationBudget)
{
  RosenbrockObjective objective(1);
  Eigen::VectorXd x(2);
  x << -1.2, 1.0;
  LBFGSOptimizer optimizer;
  optimizer.setMaximumIterations(5);
  const OptimizationResult result = optimizer.minimize(objective, x);
  EXPECT_EQ(result.Reason, StopReason::MaximumIterations);
  EXPECT_EQ(result.History.size(), 6u);
  EXPECT_EQ(objective.LastX, x);
  expectConsistentHistory(result);

  optimizer.setMaximumIterations(0);
  Eigen::VectorXd y(2);
  y << -1.2, 1.0;
  const OptimizationResult none = optimizer.minimize(objective, y);
  EXPECT_EQ(none.Reason, StopReason::MaximumIterations);
  EXPECT_EQ(none.History.size(), 1u);
}

TEST(LBFGS, CallbackAbortStopsTheRun)
{
  RosenbrockObjective objective(3);
  Eigen::VectorXd x = Eigen::VectorXd::Constant(6, -1.0);
  LBFGSOptimizer optimizer;
  int calls = 0;
  optimizer.setIterationCallback([&](const cvt::IterationRecord& row) {
    ++calls;
    return row.Iteration < 3;
  });
  const OptimizationResult result = optimizer.minimize(objective, x);
  EXPECT_EQ(result.Reason, StopReason::Aborted);
  EXPECT_EQ(calls, 4);
  EXPECT_EQ(result.History.size(), 4u);
  EXPECT_EQ(objective.LastX, x);
  expectConsistentHistory(result);
}

/// H0 = A^{-1} for a quadratic (Newton's step), counting one extra
/// "evaluation" per prepare() to check that the optimizer adds them up.
class ExactInverseHessian : public cvt::InitialInverseHessian
{
public:
  explicit ExactInverseHessian(const Eigen::MatrixXd& a) : Solver(a) {}
  int prepare(cvt::Objective&, int, const Eigen::VectorXd&, const Eigen::VectorXd&,
    const VectorView*, const VectorView*) override
  {
    ++Prepared;
    return 1;
  }
  void apply(const Eigen::VectorXd& r, Eigen::VectorXd& d) const override { d = Solver.solve(r); }
  std::string describe() const override { return ",exact"; }
  int Prepared = 0;

private:
  Eigen::LLT<Eigen::MatrixXd> Solver;
};

TEST(LBFGS, PluggableInitialInverseHessian)
{
  const int n = 30;
  QuadraticObjective objective(QuadraticObjective::randomSPD(n, 1e-3, 1e3, 51),
    randomVector(n, -1.0, 1.0, 52));
  auto h0 = std::make_shared<ExactInverseHessian>(objective.matrix());
  LBFGSOptimizer optimizer(4);
  optimizer.setInitialInverseHessian(h0);
  optimizer.setGradientTolerance(1e-9);
  EXPECT_EQ(optimizer.name(), "P-L-BFGS(4,exact)");
  Eigen::VectorXd x = randomVector(n, -2.0, 2.0, 53);
  const OptimizationResult result = optimizer.minimize(objective, x);
  // A Newton step on a quadratic, unit step first: one iteration, one
  // line-search evaluation.
  EXPECT_EQ(result.Reason, StopReason::GradientTolerance) << result.Message;
  EXPECT_EQ(result.History.size(), 2u);
  EXPECT_EQ(h0->Prepared, 1);
  EXPECT_EQ(objective.Evaluations, 2);
  EXPECT_EQ(result.final().Evaluations, objective.Evaluations + h0->Prepared);
  EXPECT_THROW(optimizer.setInitialInverseHessian(nullptr), cvt::InvalidArgumentError);
}

TEST(LBFGS, IsDeterministic)
{
  const auto run = [](Eigen::VectorXd& x, OptimizationResult& result) {
    IntervalCVTObjective objective(25, 1.0);
    x = randomVector(25, 0.0, 1.0, 61);
    LBFGSOptimizer optimizer(7);
    optimizer.setGradientTolerance(1e-13);
    result = optimizer.minimize(objective, x);
  };
  Eigen::VectorXd a;
  Eigen::VectorXd b;
  OptimizationResult ra;
  OptimizationResult rb;
  run(a, ra);
  run(b, rb);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), sizeof(double) * std::size_t(a.size())));
  ASSERT_EQ(ra.History.size(), rb.History.size());
  for (std::size_t i = 0; i < ra.History.size(); ++i)
  {
    EXPECT_EQ(ra.History[i].Energy, rb.History[i].Energy);
    EXPECT_EQ(ra.History[i].Evaluations, rb.History[i].Evaluations);
  }
}

TEST(LBFGS, RejectsBadInput)
{
  EXPECT_THROW(LBFGSOptimizer(0), cvt::InvalidArgumentError);
  LBFGSOptimizer optimizer;
  EXPECT_THROW(optimizer.setMemory(-3), cvt::InvalidArgumentError);
  EXPECT_THROW(optimizer.setMaximumIterations(-1), cvt::InvalidArgumentError);
  EXPECT_THROW(optimizer.setGradientTolerance(-1.0), cvt::InvalidArgumentError);
  RosenbrockObjective objective(2);
  Eigen::VectorXd wrongSize(3);
  wrongSize.setZero();
  EXPECT_THROW(optimizer.minimize(objective, wrongSize), cvt::InvalidArgumentError);
  Eigen::VectorXd nonFinite = Eigen::VectorXd::Zero(4);
  nonFinite[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(optimizer.minimize(objective, nonFinite), cvt::InvalidSitesError);
  optimizer.lineSearchParameters().Curvature = 2.0;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
  EXPECT_THROW(optimizer.minimize(objective, x), cvt::InvalidArgumentError);
}

} // namespace
