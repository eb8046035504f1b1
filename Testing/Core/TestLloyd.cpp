// Lloyd's method: monotone decrease of F, convergence to the exact 1D CVT,
// stagnation at a fixed point to rounding, abort, budget, history, and
// determinism.
#include "AnalyticObjectives.h"

#include "Optimization/LloydOptimizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace
{

using cvt::LloydOptimizer;
using cvt::OptimizationResult;
using cvt::StopReason;
using cvt::testing::IntervalCVTObjective;
using cvt::testing::QuadraticObjective;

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

/// F_{k+1} <= F_k up to a few ulps (exact arithmetic: strictly monotone).
void expectMonotoneEnergy(const OptimizationResult& result)
{
  for (std::size_t i = 1; i < result.History.size(); ++i)
  {
    const double previous = result.History[i - 1].Energy;
    EXPECT_LE(result.History[i].Energy,
      previous + 4.0 * std::numeric_limits<double>::epsilon() * std::abs(previous))
      << "iteration " << i;
  }
}

/// One evaluation per iteration, rows numbered 0, 1, 2, ...
void expectLloydHistory(const OptimizationResult& result)
{
  ASSERT_FALSE(result.History.empty());
  EXPECT_FALSE(result.Message.empty());
  for (std::size_t i = 0; i < result.History.size(); ++i)
  {
    EXPECT_EQ(result.History[i].Iteration, static_cast<int>(i));
    EXPECT_EQ(result.History[i].Evaluations, static_cast<long long>(i) + 1);
    if (i > 0)
    {
      EXPECT_GE(result.History[i].Seconds, result.History[i - 1].Seconds);
    }
  }
}

TEST(Lloyd, DecreasesEnergyAndFindsTheOneDimensionalCVT)
{
  IntervalCVTObjective objective(6, 3.0);
  Eigen::VectorXd x = randomVector(6, 0.0, 3.0, 1);
  LloydOptimizer optimizer;
  optimizer.setGradientTolerance(1e-11);
  optimizer.setMaximumIterations(5000);
  const OptimizationResult result = optimizer.minimize(objective, x);
  EXPECT_EQ(result.Reason, StopReason::GradientTolerance) << result.Message;
  EXPECT_GT(result.History.size(), 10u) << "a random start is not a CVT";
  expectMonotoneEnergy(result);
  expectLloydHistory(result);
  EXPECT_FALSE(objective.EvaluatedOutside);
  Eigen::VectorXd sorted = x;
  std::sort(sorted.data(), sorted.data() + sorted.size());
  EXPECT_LE((sorted - objective.exactCVT()).lpNorm<Eigen::Infinity>(), 1e-10);
  EXPECT_NEAR(result.final().Energy, objective.exactEnergy(), 1e-14);
  EXPECT_EQ(objective.LastX, x);
  EXPECT_EQ(optimizer.name(), "Lloyd");
}

TEST(Lloyd, JacobiMapOfDiagonallyDominantQuadraticDecreasesMonotonically)
{
  // c = x - g / (2 m) with m_i = A_ii / 2 is the Jacobi iteration; it
  // decreases F when 2 D - A is positive definite (diagonal dominance).
  const int n = 30;
  QuadraticObjective objective(QuadraticObjective::diagonallyDominant(n, 3),
    randomVector(n, -1.0, 1.0, 4), 3);
  Eigen::VectorXd x = randomVector(n, -5.0, 5.0, 5);
  LloydOptimizer optimizer;
  optimizer.setGradientTolerance(1e-10);
  const OptimizationResult result = optimizer.minimize(objective, x);
  EXPECT_EQ(result.Reason, StopReason::GradientTolerance) << result.Message;
  expectMonotoneEnergy(result);
  expectLloydHistory(result);
  // The history's F and |g| are those of the objective at the recorded x.
  Eigen::VectorXd g;
  QuadraticObjective probe(objective.matrix(), objective.minimiser(), 3);
  EXPECT_EQ(probe.evaluate(x, g), result.final().Energy);
  EXPECT_EQ(g.norm(), result.final().GradientNorm);
  EXPECT_LE((x - objective.minimiser()).norm(), 1e-9);
}

TEST(Lloyd, StopsWhenTheSitesNoLongerMove)
{
  // Tolerance 0 cannot be met exactly; at the fixed point to rounding the
  // sites stop moving and Lloyd must say so instead of using the budget.
  IntervalCVTObjective objective(3, 1.0);
  Eigen::VectorXd x(3);
  x << 0.05, 0.5, 0.6;
  LloydOptimizer optimizer;
  optimizer.setGradientTolerance(0.0);
  optimizer.setMaximumIterations(100000);
  const OptimizationResult result = optimizer.minimize(objective, x);
  EXPECT_EQ(result.Reason, StopReason::Stagnation) << result.Message;
  EXPECT_LT(result.History.size(), 100000u);
  EXPECT_LE((x - objective.exactCVT()).lpNorm<Eigen::Infinity>(), 1e-14);
  EXPECT_EQ(objective.LastX, x);

  // A start exactly at the CVT: |g| = 0 at once.
  Eigen::VectorXd exact(4);
  exact << 0.125, 0.375, 0.625, 0.875;
  IntervalCVTObjective four(4, 1.0);
  const OptimizationResult atOnce = optimizer.minimize(four, exact);
  EXPECT_EQ(atOnce.Reason, StopReason::GradientTolerance);
  EXPECT_EQ(atOnce.History.size(), 1u);
}

TEST(Lloyd, HonoursBudgetAndAbort)
{
  IntervalCVTObjective objective(10, 1.0);
  Eigen::VectorXd x = randomVector(10, 0.0, 1.0, 7);
  LloydOptimizer optimizer;
  optimizer.setMaximumIterations(10);
  const OptimizationResult result = optimizer.minimize(objective, x);
  EXPECT_EQ(result.Reason, StopReason::MaximumIterations);
  EXPECT_EQ(result.History.size(), 11u);
  EXPECT_EQ(objective.LastX, x);
  expectLloydHistory(result);

  optimizer.setMaximumIterations(1000);
  optimizer.setIterationCallback([](const cvt::IterationRecord& row) { return row.Iteration < 2; });
  Eigen::VectorXd y = randomVector(10, 0.0, 1.0, 8);
  const OptimizationResult aborted = optimizer.minimize(objective, y);
  EXPECT_EQ(aborted.Reason, StopReason::Aborted);
  EXPECT_EQ(aborted.History.size(), 3u);
  EXPECT_EQ(objective.LastX, y);
}

TEST(Lloyd, IsDeterministic)
{
  const auto run = [](Eigen::VectorXd& x) {
    IntervalCVTObjective objective(20, 1.0);
    x = randomVector(20, 0.0, 1.0, 9);
    LloydOptimizer optimizer;
    optimizer.setMaximumIterations(300);
    return optimizer.minimize(objective, x);
  };
  Eigen::VectorXd a;
  Eigen::VectorXd b;
  const OptimizationResult ra = run(a);
  const OptimizationResult rb = run(b);
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), sizeof(double) * std::size_t(a.size())));
  ASSERT_EQ(ra.History.size(), rb.History.size());
  for (std::size_t i = 0; i < ra.History.size(); ++i)
  {
    EXPECT_EQ(ra.History[i].Energy, rb.History[i].Energy);
  }
}

TEST(Lloyd, RejectsBadInput)
{
  IntervalCVTObjective objective(4, 1.0);
  LloydOptimizer optimizer;
  Eigen::VectorXd wrongSize = Eigen::VectorXd::Constant(5, 0.5);
  EXPECT_THROW(optimizer.minimize(objective, wrongSize), cvt::InvalidArgumentError);
  Eigen::VectorXd nonFinite(4);
  nonFinite << 0.1, 0.2, std::numeric_limits<double>::infinity(), 0.4;
  EXPECT_THROW(optimizer.minimize(objective, nonFinite), cvt::InvalidSitesError);
}

} // namespace
