// Cost of the optimizers themselves, without the CVT energy: the two-loop
// recursion of L-BFGS(M) and an L-BFGS iteration's own work (direction, line
// search bookkeeping, pair update) measured on an O(n) objective whose time
// is subtracted. n = number of coordinates (2 per planar site).
#include "Common/ProcessTime.h"
#include "Common/Random.h"
#include "Optimization/CorrectionMemory.h"
#include "Optimization/LBFGSOptimizer.h"

#include <benchmark/benchmark.h>

#include <ctime>

// CPU time of this thread: the machine is shared, wall time is not ours.
using cvt::examples::threadCpuSeconds;

namespace
{

/// H0 = I / 2.
class HalfIdentity : public cvt::InitialInverseHessian
{
public:
  int prepare(cvt::Objective&, int, const Eigen::VectorXd&, const Eigen::VectorXd&,
    const VectorView*, const VectorView*) override
  {
    return 0;
  }
  void apply(const Eigen::VectorXd& r, Eigen::VectorXd& d) const override { d = 0.5 * r; }
};

void TwoLoopRecursion(benchmark::State& state)
{
  const Eigen::Index n = state.range(0);
  const int memory = static_cast<int>(state.range(1));
  cvt::RandomGenerator random(1);
  cvt::CorrectionMemory pairs(memory, n);
  for (int k = 0; k < memory; ++k)
  {
    cvt::CorrectionMemory::Vector s = pairs.nextS();
    cvt::CorrectionMemory::Vector y = pairs.nextY();
    for (Eigen::Index i = 0; i < n; ++i)
    {
      s[i] = random.uniform(-1.0, 1.0);
      y[i] = s[i] * random.uniform(1.0, 2.0);
    }
    pairs.commit();
  }
  Eigen::VectorXd g(n);
  for (Eigen::Index i = 0; i < n; ++i)
  {
    g[i] = random.uniform(-1.0, 1.0);
  }
  Eigen::VectorXd d(n);
  const HalfIdentity h0;
  for (auto _ : state)
  {
    pairs.direction(g, h0, d);
    benchmark::DoNotOptimize(d.data());
  }
}
BENCHMARK(TwoLoopRecursion)
  ->Args({ 4000, 7 })
  ->Args({ 4000, 20 })
  ->Args({ 2000000, 7 })
  ->Args({ 2000000, 20 })
  ->Unit(benchmark::kMicrosecond);

/// F = sum_i l_i (x_i - 1)^2 / 2, l_i in [1e-5, 1e-1] (condition 1e4, so
/// L-BFGS does not finish early); times its own evaluations.
class SeparableQuadratic : public cvt::Objective
{
public:
  explicit SeparableQuadratic(Eigen::Index n) : L(n), M(n), C(n)
  {
    cvt::RandomGenerator random(2);
    for (Eigen::Index i = 0; i < n; ++i)
    {
      L[i] = std::pow(10.0, random.uniform(-5.0, -1.0));
    }
    M = 0.5 * L;
  }
  int dimension() const override { return 2; }
  Eigen::Index numberOfSites() const override { return L.size() / 2; }
  using Objective::evaluate;
  double evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& g, Eigen::SparseMatrix<double>*) override
  {
    const double start = threadCpuSeconds();
    g = (L.array() * (x.array() - 1.0)).matrix();
    const double f = 0.5 * (x.array() - 1.0).matrix().dot(g);
    C = x - g.cwiseQuotient(2.0 * M);
    Seconds += threadCpuSeconds() - start;
    return f;
  }
  const Eigen::VectorXd& masses() const override { return M; }
  const Eigen::VectorXd& centroids() const override { return C; }
  void lloydMap(const Eigen::VectorXd&, Eigen::VectorXd& next) const override { next = C; }
  double Seconds = 0.0;

private:
  Eigen::VectorXd L;
  Eigen::VectorXd M;
  Eigen::VectorXd C;
};

/// A whole L-BFGS run on the O(n) objective; the counter "overhead/it" is
/// the CPU time per iteration spent outside the objective (direction, line
/// search, pair update, history), the optimizer's own cost.
void LBFGSIterationOverhead(benchmark::State& state)
{
  const Eigen::Index n = state.range(0);
  const int memory = static_cast<int>(state.range(1));
  const int iterations = n > 100000 ? 20 : 200;
  double overhead = 0.0;
  double calls = 0.0;
  long long runs = 0;
  for (auto _ : state)
  {
    SeparableQuadratic objective(n);
    cvt::RandomGenerator random(3);
    Eigen::VectorXd x(n);
    for (Eigen::Index i = 0; i < n; ++i)
    {
      x[i] = random.uniform(-1.0, 1.0);
    }
    cvt::LBFGSOptimizer optimizer(memory);
    optimizer.setGradientTolerance(0.0);
    optimizer.setMaximumIterations(iterations);
    const double start = threadCpuSeconds();
    const cvt::OptimizationResult result = optimizer.minimize(objective, x);
    const double total = threadCpuSeconds() - start;
    const int done = std::max(1, result.final().Iteration);
    overhead += (total - objective.Seconds) / done;
    calls += double(result.final().Evaluations) / done;
    ++runs;
  }
  state.counters["overhead/it(us)"] = 1e6 * overhead / double(runs);
  state.counters["calls/it"] = calls / double(runs);
}
BENCHMARK(LBFGSIterationOverhead)
  ->Args({ 4000, 7 })
  ->Args({ 4000, 20 })
  ->Args({ 2000000, 7 })
  ->Iterations(3)
  ->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
