// Cost of the second-order machinery on the paper's Example 3 (octagon,
// rho = 1), single-threaded, at two states of the same 2000 sites:
//   random     the initial random sites (Hessian indefinite),
//   converged  after L-BFGS(7) to |grad F| <= 1e-7 (a stable CVT: positive
//              definite).
// Benchmarks (argument: state 0 = random, 1 = converged):
//   EvaluateGradient          energy + gradient (the baseline of one evaluation)
//   EvaluateWithHessian       energy + gradient + sparse Hessian assembly
//   FactorShiftedLDLT         ModifiedCholesky::ShiftedLDLT, symbolic analysis reused
//   FactorShiftedLDLTNewPattern  the same, the pattern changing every call
//                             (ordering and symbolic analysis every time)
//   FactorIncomplete          ModifiedCholesky::IncompleteCholesky
//   AssembleAndFactor         EvaluateWithHessian + FactorShiftedLDLT (the goal:
//                             < 5 ms for 2000 sites)
//   Solve<variant>            one solve with the factor (the P-L-BFGS H0 step)
// Counters: attempts (factorisations per call), shift.
//
//   cvt_benchmark_hessian [--benchmark_filter=...] [--sites N]
#include "Density/Density.h"
#include "Domain/PolygonDomain.h"
#include "Objective/PlanarCVTObjective.h"
#include "Optimization/LBFGSOptimizer.h"
#include "Optimization/ModifiedCholesky.h"
#include "Sampling/RandomSites.h"

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>

namespace
{
long long Sites = 2000;

/// The factorisation as Newton and P-L-BFGS configure it (ordering on the
/// graph of the sites).
cvt::ModifiedCholesky makeCholesky(cvt::ModifiedCholesky::Variant variant)
{
  cvt::ModifiedCholesky::Parameters parameters;
  parameters.BlockSize = 2;
  return cvt::ModifiedCholesky(variant, parameters);
}

cvt::PolygonDomain octagon()
{
  cvt::PolygonLoop loop;
  for (int i = 0; i < 8; ++i)
  {
    loop.emplace_back(2.0 * std::cos(M_PI * i / 4), 2.0 * std::sin(M_PI * i / 4));
  }
  return cvt::PolygonDomain({ loop });
}

struct State
{
  Eigen::VectorXd X;
  Eigen::SparseMatrix<double> Hessian;
};

/// The two states, computed once.
const State& state(int which)
{
  static std::unique_ptr<State> states[2];
  if (!states[which])
  {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
    auto s = std::make_unique<State>();
    const cvt::PolygonDomain domain = octagon();
    s->X = cvt::randomSites(domain, cvt::Density(), Sites, 1);
    cvt::PlanarCVTObjective objective(domain, cvt::Density(), Sites);
    if (which == 1)
    {
      cvt::LBFGSOptimizer lbfgs(7);
      lbfgs.setGradientTolerance(1e-7);
      lbfgs.minimize(objective, s->X);
    }
    Eigen::VectorXd g;
    objective.evaluate(s->X, g, &s->Hessian);
    states[which] = std::move(s);
  }
  return *states[which];
}

/// An evaluation loop that alternates between x and a nearby configuration,
/// as optimizers do (the triangulation is repaired, not rebuilt).
template <typename Body>
void evaluationLoop(benchmark::State& bench, bool withHessian, Body&& after)
{
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  const Eigen::VectorXd& x = state(static_cast<int>(bench.range(0))).X;
  Eigen::VectorXd moved = x;
  for (Eigen::Index k = 0; k < x.size(); ++k)
  {
    moved[k] *= 1.0 - 1e-9 * ((k * 7919) % 13 - 6);
  }
  cvt::PlanarCVTObjective objective(octagon(), cvt::Density(), Sites);
  Eigen::VectorXd g;
  Eigen::SparseMatrix<double> h;
  objective.evaluate(x, g, withHessian ? &h : nullptr);
  bool flip = false;
  for (auto _ : bench)
  {
    benchmark::DoNotOptimize(objective.evaluate(flip ? x : moved, g, withHessian ? &h : nullptr));
    after(h);
    flip = !flip;
  }
}

void EvaluateGradient(benchmark::State& bench)
{
  evaluationLoop(bench, false, [](const Eigen::SparseMatrix<double>&) {});
}
BENCHMARK(EvaluateGradient)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void EvaluateWithHessian(benchmark::State& bench)
{
  evaluationLoop(bench, true, [](const Eigen::SparseMatrix<double>&) {});
}
BENCHMARK(EvaluateWithHessian)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void AssembleAndFactor(benchmark::State& bench)
{
  cvt::ModifiedCholesky cholesky = makeCholesky(cvt::ModifiedCholesky::Variant::ShiftedLDLT);
  int attempts = 0, calls = 0;
  evaluationLoop(bench, true, [&](const Eigen::SparseMatrix<double>& h) {
    cholesky.factorize(h);
    attempts += cholesky.statistics().Attempts;
    ++calls;
  });
  bench.counters["attempts"] = double(attempts) / std::max(calls, 1);
}
BENCHMARK(AssembleAndFactor)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void factorLoop(benchmark::State& bench, cvt::ModifiedCholesky::Variant variant)
{
  const Eigen::SparseMatrix<double>& h = state(static_cast<int>(bench.range(0))).Hessian;
  cvt::ModifiedCholesky cholesky = makeCholesky(variant);
  cholesky.factorize(h); // the analysis of the pattern, reused below
  int attempts = 0, calls = 0;
  for (auto _ : bench)
  {
    cholesky.factorize(h);
    attempts += cholesky.statistics().Attempts;
    ++calls;
  }
  bench.counters["attempts"] = double(attempts) / std::max(calls, 1);
  bench.counters["shift"] = cholesky.statistics().Shift;
}

void FactorShiftedLDLT(benchmark::State& bench)
{
  factorLoop(bench, cvt::ModifiedCholesky::Variant::ShiftedLDLT);
}
BENCHMARK(FactorShiftedLDLT)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void FactorShiftedLDLTNewPattern(benchmark::State& bench)
{
  // Alternates the two states' Hessians (different Delaunay graphs): every
  // call orders and analyses the pattern anew, as after a combinatorial change.
  const Eigen::SparseMatrix<double>* h[2] = { &state(0).Hessian, &state(1).Hessian };
  cvt::ModifiedCholesky cholesky = makeCholesky(cvt::ModifiedCholesky::Variant::ShiftedLDLT);
  int attempts = 0, calls = 0;
  for (auto _ : bench)
  {
    cholesky.factorize(*h[calls % 2]);
    attempts += cholesky.statistics().Attempts;
    ++calls;
  }
  bench.counters["attempts"] = double(attempts) / std::max(calls, 1);
}
BENCHMARK(FactorShiftedLDLTNewPattern)->Unit(benchmark::kMillisecond);

void FactorIncomplete(benchmark::State& bench)
{
  factorLoop(bench, cvt::ModifiedCholesky::Variant::IncompleteCholesky);
}
BENCHMARK(FactorIncomplete)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void solveLoop(benchmark::State& bench, cvt::ModifiedCholesky::Variant variant)
{
  const Eigen::SparseMatrix<double>& h = state(static_cast<int>(bench.range(0))).Hessian;
  cvt::ModifiedCholesky cholesky = makeCholesky(variant);
  cholesky.factorize(h);
  const Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(h.rows(), -1.0, 1.0);
  Eigen::VectorXd d;
  for (auto _ : bench)
  {
    cholesky.solve(r, d);
    benchmark::DoNotOptimize(d.data());
  }
}

void SolveShiftedLDLT(benchmark::State& bench)
{
  solveLoop(bench, cvt::ModifiedCholesky::Variant::ShiftedLDLT);
}
BENCHMARK(SolveShiftedLDLT)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void SolveIncomplete(benchmark::State& bench)
{
  solveLoop(bench, cvt::ModifiedCholesky::Variant::IncompleteCholesky);
}
BENCHMARK(SolveIncomplete)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
} // namespace

int main(int argc, char** argv)
{
  // --sites N is ours; the rest goes to Google Benchmark.
  int kept = 1;
  for (int a = 1; a < argc; ++a)
  {
    if (std::strcmp(argv[a], "--sites") == 0 && a + 1 < argc)
    {
      Sites = std::atoll(argv[++a]);
    }
    else
    {
      argv[kept++] = argv[a];
    }
  }
  argc = kept;
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
